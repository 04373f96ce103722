// s2m::wordpiece_tokenizer: BERT's tokenizer (the uncased BERT vocabulary of MiniLM and BERT-base:
// vocab.txt, one token a line, the id of a token is its line number minus one), as HuggingFace's
// BertTokenizer does it:
//
//   1. Clean: drop NUL, U+FFFD and control characters (Unicode C*: Cc other than tab, newline and
//      carriage return, Cf, Co and the noncharacters; the unassigned code points, Cn, are kept as
//      letters); whitespace (space, tab, newline, carriage return, Zs, U+2028 and U+2029) separates
//      words. Bytes that are not valid UTF-8 are dropped, as the U+FFFD a decoder would put in their
//      place is.
//   2. CJK ideographs (the CJK Unified Ideographs and their extensions A to F, the compatibility
//      ideographs) are words of their own; kana and hangul are not.
//   3. Lowercase (Python's str.lower for every single-character mapping of Unicode 14, and U+0130
//      to "i" plus U+0307; not the context-dependent final sigma: capital sigma always gives
//      U+03C3), then strip accents: NFD, and drop the nonspacing marks (Mn, every range of Unicode
//      14). The decompositions covered are those of Latin-1 Supplement, Latin Extended-A and -B,
//      Latin Extended Additional (Vietnamese), Greek and Coptic, Cyrillic (U+0400..U+04FF), kana
//      with (semi-)voiced marks and Hangul syllables (to their jamo, as NFD does); a precomposed
//      letter of another block (Greek Extended, Indic nukta letters, the CJK compatibility
//      ideographs' unified forms) keeps its form, while a combining mark that follows a letter is
//      always dropped. Both steps are options (wordpiece_options), on by default as for uncased BERT.
//   4. Punctuation (the ASCII symbols 33-47, 58-64, 91-96, 123-126 and Unicode P*, every range) are
//      words of their own.
//   5. WordPiece: each word is split greedily, longest match first, into vocabulary pieces, the
//      pieces after the first spelled with "##"; a word with no such split, or longer than 100
//      code points, is one [UNK].
//
// encode() adds [CLS] and [SEP] and truncates the pieces to fit max_length. Not done: the NFC step
// before step 3 (stripping accents makes it moot), and special tokens spelled in the text ("[MASK]"
// is tokenized as the characters it has). tools/train/bert_reference.py has the same steps in
// Python, transcribed from HuggingFace's tokenization_bert.py with unicodedata.
//
//   const auto tok = s2m::wordpiece_tokenizer::load("all-MiniLM-L6-v2/vocab.txt");
//   std::vector<std::int32_t> ids = tok.encode("A man walks slowly.", 256);  // 101 ... 102
//
// A vocabulary must have [PAD], [UNK], [CLS] and [SEP] ([MASK] is optional); an empty line, a
// duplicate token, a token with a space or tab and a line that is not UTF-8 are errors
// (`file:line: what`); CRLF line ends and a byte-order mark are fine. pieces() and encode() into a
// span never allocate (a word is at most 100 code points, kept on the stack), and tokenizing never
// fails: any bytes are a text.
#pragma once

#include <s2m/core/error.hpp>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

namespace wordpiece_detail {

struct code_range {
    char32_t first, last;
};
struct lower_run {
    char32_t first, last;
    std::int32_t delta;
    std::uint32_t step;
};

// The tables below were generated with Python 3.11's unicodedata (Unicode 14.0).
// Unicode P* (punctuation) above ASCII: 180 ranges.
inline constexpr code_range punctuation[] = {
    {0xA1, 0xA1}, {0xA7, 0xA7}, {0xAB, 0xAB}, {0xB6, 0xB7}, {0xBB, 0xBB}, {0xBF, 0xBF},
    {0x37E, 0x37E}, {0x387, 0x387}, {0x55A, 0x55F}, {0x589, 0x58A}, {0x5BE, 0x5BE}, {0x5C0, 0x5C0},
    {0x5C3, 0x5C3}, {0x5C6, 0x5C6}, {0x5F3, 0x5F4}, {0x609, 0x60A}, {0x60C, 0x60D}, {0x61B, 0x61B},
    {0x61D, 0x61F}, {0x66A, 0x66D}, {0x6D4, 0x6D4}, {0x700, 0x70D}, {0x7F7, 0x7F9}, {0x830, 0x83E},
    {0x85E, 0x85E}, {0x964, 0x965}, {0x970, 0x970}, {0x9FD, 0x9FD}, {0xA76, 0xA76}, {0xAF0, 0xAF0},
    {0xC77, 0xC77}, {0xC84, 0xC84}, {0xDF4, 0xDF4}, {0xE4F, 0xE4F}, {0xE5A, 0xE5B}, {0xF04, 0xF12},
    {0xF14, 0xF14}, {0xF3A, 0xF3D}, {0xF85, 0xF85}, {0xFD0, 0xFD4}, {0xFD9, 0xFDA},
    {0x104A, 0x104F}, {0x10FB, 0x10FB}, {0x1360, 0x1368}, {0x1400, 0x1400}, {0x166E, 0x166E},
    {0x169B, 0x169C}, {0x16EB, 0x16ED}, {0x1735, 0x1736}, {0x17D4, 0x17D6}, {0x17D8, 0x17DA},
    {0x1800, 0x180A}, {0x1944, 0x1945}, {0x1A1E, 0x1A1F}, {0x1AA0, 0x1AA6}, {0x1AA8, 0x1AAD},
    {0x1B5A, 0x1B60}, {0x1B7D, 0x1B7E}, {0x1BFC, 0x1BFF}, {0x1C3B, 0x1C3F}, {0x1C7E, 0x1C7F},
    {0x1CC0, 0x1CC7}, {0x1CD3, 0x1CD3}, {0x2010, 0x2027}, {0x2030, 0x2043}, {0x2045, 0x2051},
    {0x2053, 0x205E}, {0x207D, 0x207E}, {0x208D, 0x208E}, {0x2308, 0x230B}, {0x2329, 0x232A},
    {0x2768, 0x2775}, {0x27C5, 0x27C6}, {0x27E6, 0x27EF}, {0x2983, 0x2998}, {0x29D8, 0x29DB},
    {0x29FC, 0x29FD}, {0x2CF9, 0x2CFC}, {0x2CFE, 0x2CFF}, {0x2D70, 0x2D70}, {0x2E00, 0x2E2E},
    {0x2E30, 0x2E4F}, {0x2E52, 0x2E5D}, {0x3001, 0x3003}, {0x3008, 0x3011}, {0x3014, 0x301F},
    {0x3030, 0x3030}, {0x303D, 0x303D}, {0x30A0, 0x30A0}, {0x30FB, 0x30FB}, {0xA4FE, 0xA4FF},
    {0xA60D, 0xA60F}, {0xA673, 0xA673}, {0xA67E, 0xA67E}, {0xA6F2, 0xA6F7}, {0xA874, 0xA877},
    {0xA8CE, 0xA8CF}, {0xA8F8, 0xA8FA}, {0xA8FC, 0xA8FC}, {0xA92E, 0xA92F}, {0xA95F, 0xA95F},
    {0xA9C1, 0xA9CD}, {0xA9DE, 0xA9DF}, {0xAA5C, 0xAA5F}, {0xAADE, 0xAADF}, {0xAAF0, 0xAAF1},
    {0xABEB, 0xABEB}, {0xFD3E, 0xFD3F}, {0xFE10, 0xFE19}, {0xFE30, 0xFE52}, {0xFE54, 0xFE61},
    {0xFE63, 0xFE63}, {0xFE68, 0xFE68}, {0xFE6A, 0xFE6B}, {0xFF01, 0xFF03}, {0xFF05, 0xFF0A},
    {0xFF0C, 0xFF0F}, {0xFF1A, 0xFF1B}, {0xFF1F, 0xFF20}, {0xFF3B, 0xFF3D}, {0xFF3F, 0xFF3F},
    {0xFF5B, 0xFF5B}, {0xFF5D, 0xFF5D}, {0xFF5F, 0xFF65}, {0x10100, 0x10102}, {0x1039F, 0x1039F},
    {0x103D0, 0x103D0}, {0x1056F, 0x1056F}, {0x10857, 0x10857}, {0x1091F, 0x1091F},
    {0x1093F, 0x1093F}, {0x10A50, 0x10A58}, {0x10A7F, 0x10A7F}, {0x10AF0, 0x10AF6},
    {0x10B39, 0x10B3F}, {0x10B99, 0x10B9C}, {0x10EAD, 0x10EAD}, {0x10F55, 0x10F59},
    {0x10F86, 0x10F89}, {0x11047, 0x1104D}, {0x110BB, 0x110BC}, {0x110BE, 0x110C1},
    {0x11140, 0x11143}, {0x11174, 0x11175}, {0x111C5, 0x111C8}, {0x111CD, 0x111CD},
    {0x111DB, 0x111DB}, {0x111DD, 0x111DF}, {0x11238, 0x1123D}, {0x112A9, 0x112A9},
    {0x1144B, 0x1144F}, {0x1145A, 0x1145B}, {0x1145D, 0x1145D}, {0x114C6, 0x114C6},
    {0x115C1, 0x115D7}, {0x11641, 0x11643}, {0x11660, 0x1166C}, {0x116B9, 0x116B9},
    {0x1173C, 0x1173E}, {0x1183B, 0x1183B}, {0x11944, 0x11946}, {0x119E2, 0x119E2},
    {0x11A3F, 0x11A46}, {0x11A9A, 0x11A9C}, {0x11A9E, 0x11AA2}, {0x11C41, 0x11C45},
    {0x11C70, 0x11C71}, {0x11EF7, 0x11EF8}, {0x11FFF, 0x11FFF}, {0x12470, 0x12474},
    {0x12FF1, 0x12FF2}, {0x16A6E, 0x16A6F}, {0x16AF5, 0x16AF5}, {0x16B37, 0x16B3B},
    {0x16B44, 0x16B44}, {0x16E97, 0x16E9A}, {0x16FE2, 0x16FE2}, {0x1BC9F, 0x1BC9F},
    {0x1DA87, 0x1DA8B}, {0x1E95E, 0x1E95F},
};
// Unicode Mn (nonspacing marks, what NFD leaves after a base letter): 336 ranges.
inline constexpr code_range nonspacing_marks[] = {
    {0x300, 0x36F}, {0x483, 0x487}, {0x591, 0x5BD}, {0x5BF, 0x5BF}, {0x5C1, 0x5C2}, {0x5C4, 0x5C5},
    {0x5C7, 0x5C7}, {0x610, 0x61A}, {0x64B, 0x65F}, {0x670, 0x670}, {0x6D6, 0x6DC}, {0x6DF, 0x6E4},
    {0x6E7, 0x6E8}, {0x6EA, 0x6ED}, {0x711, 0x711}, {0x730, 0x74A}, {0x7A6, 0x7B0}, {0x7EB, 0x7F3},
    {0x7FD, 0x7FD}, {0x816, 0x819}, {0x81B, 0x823}, {0x825, 0x827}, {0x829, 0x82D}, {0x859, 0x85B},
    {0x898, 0x89F}, {0x8CA, 0x8E1}, {0x8E3, 0x902}, {0x93A, 0x93A}, {0x93C, 0x93C}, {0x941, 0x948},
    {0x94D, 0x94D}, {0x951, 0x957}, {0x962, 0x963}, {0x981, 0x981}, {0x9BC, 0x9BC}, {0x9C1, 0x9C4},
    {0x9CD, 0x9CD}, {0x9E2, 0x9E3}, {0x9FE, 0x9FE}, {0xA01, 0xA02}, {0xA3C, 0xA3C}, {0xA41, 0xA42},
    {0xA47, 0xA48}, {0xA4B, 0xA4D}, {0xA51, 0xA51}, {0xA70, 0xA71}, {0xA75, 0xA75}, {0xA81, 0xA82},
    {0xABC, 0xABC}, {0xAC1, 0xAC5}, {0xAC7, 0xAC8}, {0xACD, 0xACD}, {0xAE2, 0xAE3}, {0xAFA, 0xAFF},
    {0xB01, 0xB01}, {0xB3C, 0xB3C}, {0xB3F, 0xB3F}, {0xB41, 0xB44}, {0xB4D, 0xB4D}, {0xB55, 0xB56},
    {0xB62, 0xB63}, {0xB82, 0xB82}, {0xBC0, 0xBC0}, {0xBCD, 0xBCD}, {0xC00, 0xC00}, {0xC04, 0xC04},
    {0xC3C, 0xC3C}, {0xC3E, 0xC40}, {0xC46, 0xC48}, {0xC4A, 0xC4D}, {0xC55, 0xC56}, {0xC62, 0xC63},
    {0xC81, 0xC81}, {0xCBC, 0xCBC}, {0xCBF, 0xCBF}, {0xCC6, 0xCC6}, {0xCCC, 0xCCD}, {0xCE2, 0xCE3},
    {0xD00, 0xD01}, {0xD3B, 0xD3C}, {0xD41, 0xD44}, {0xD4D, 0xD4D}, {0xD62, 0xD63}, {0xD81, 0xD81},
    {0xDCA, 0xDCA}, {0xDD2, 0xDD4}, {0xDD6, 0xDD6}, {0xE31, 0xE31}, {0xE34, 0xE3A}, {0xE47, 0xE4E},
    {0xEB1, 0xEB1}, {0xEB4, 0xEBC}, {0xEC8, 0xECD}, {0xF18, 0xF19}, {0xF35, 0xF35}, {0xF37, 0xF37},
    {0xF39, 0xF39}, {0xF71, 0xF7E}, {0xF80, 0xF84}, {0xF86, 0xF87}, {0xF8D, 0xF97}, {0xF99, 0xFBC},
    {0xFC6, 0xFC6}, {0x102D, 0x1030}, {0x1032, 0x1037}, {0x1039, 0x103A}, {0x103D, 0x103E},
    {0x1058, 0x1059}, {0x105E, 0x1060}, {0x1071, 0x1074}, {0x1082, 0x1082}, {0x1085, 0x1086},
    {0x108D, 0x108D}, {0x109D, 0x109D}, {0x135D, 0x135F}, {0x1712, 0x1714}, {0x1732, 0x1733},
    {0x1752, 0x1753}, {0x1772, 0x1773}, {0x17B4, 0x17B5}, {0x17B7, 0x17BD}, {0x17C6, 0x17C6},
    {0x17C9, 0x17D3}, {0x17DD, 0x17DD}, {0x180B, 0x180D}, {0x180F, 0x180F}, {0x1885, 0x1886},
    {0x18A9, 0x18A9}, {0x1920, 0x1922}, {0x1927, 0x1928}, {0x1932, 0x1932}, {0x1939, 0x193B},
    {0x1A17, 0x1A18}, {0x1A1B, 0x1A1B}, {0x1A56, 0x1A56}, {0x1A58, 0x1A5E}, {0x1A60, 0x1A60},
    {0x1A62, 0x1A62}, {0x1A65, 0x1A6C}, {0x1A73, 0x1A7C}, {0x1A7F, 0x1A7F}, {0x1AB0, 0x1ABD},
    {0x1ABF, 0x1ACE}, {0x1B00, 0x1B03}, {0x1B34, 0x1B34}, {0x1B36, 0x1B3A}, {0x1B3C, 0x1B3C},
    {0x1B42, 0x1B42}, {0x1B6B, 0x1B73}, {0x1B80, 0x1B81}, {0x1BA2, 0x1BA5}, {0x1BA8, 0x1BA9},
    {0x1BAB, 0x1BAD}, {0x1BE6, 0x1BE6}, {0x1BE8, 0x1BE9}, {0x1BED, 0x1BED}, {0x1BEF, 0x1BF1},
    {0x1C2C, 0x1C33}, {0x1C36, 0x1C37}, {0x1CD0, 0x1CD2}, {0x1CD4, 0x1CE0}, {0x1CE2, 0x1CE8},
    {0x1CED, 0x1CED}, {0x1CF4, 0x1CF4}, {0x1CF8, 0x1CF9}, {0x1DC0, 0x1DFF}, {0x20D0, 0x20DC},
    {0x20E1, 0x20E1}, {0x20E5, 0x20F0}, {0x2CEF, 0x2CF1}, {0x2D7F, 0x2D7F}, {0x2DE0, 0x2DFF},
    {0x302A, 0x302D}, {0x3099, 0x309A}, {0xA66F, 0xA66F}, {0xA674, 0xA67D}, {0xA69E, 0xA69F},
    {0xA6F0, 0xA6F1}, {0xA802, 0xA802}, {0xA806, 0xA806}, {0xA80B, 0xA80B}, {0xA825, 0xA826},
    {0xA82C, 0xA82C}, {0xA8C4, 0xA8C5}, {0xA8E0, 0xA8F1}, {0xA8FF, 0xA8FF}, {0xA926, 0xA92D},
    {0xA947, 0xA951}, {0xA980, 0xA982}, {0xA9B3, 0xA9B3}, {0xA9B6, 0xA9B9}, {0xA9BC, 0xA9BD},
    {0xA9E5, 0xA9E5}, {0xAA29, 0xAA2E}, {0xAA31, 0xAA32}, {0xAA35, 0xAA36}, {0xAA43, 0xAA43},
    {0xAA4C, 0xAA4C}, {0xAA7C, 0xAA7C}, {0xAAB0, 0xAAB0}, {0xAAB2, 0xAAB4}, {0xAAB7, 0xAAB8},
    {0xAABE, 0xAABF}, {0xAAC1, 0xAAC1}, {0xAAEC, 0xAAED}, {0xAAF6, 0xAAF6}, {0xABE5, 0xABE5},
    {0xABE8, 0xABE8}, {0xABED, 0xABED}, {0xFB1E, 0xFB1E}, {0xFE00, 0xFE0F}, {0xFE20, 0xFE2F},
    {0x101FD, 0x101FD}, {0x102E0, 0x102E0}, {0x10376, 0x1037A}, {0x10A01, 0x10A03},
    {0x10A05, 0x10A06}, {0x10A0C, 0x10A0F}, {0x10A38, 0x10A3A}, {0x10A3F, 0x10A3F},
    {0x10AE5, 0x10AE6}, {0x10D24, 0x10D27}, {0x10EAB, 0x10EAC}, {0x10F46, 0x10F50},
    {0x10F82, 0x10F85}, {0x11001, 0x11001}, {0x11038, 0x11046}, {0x11070, 0x11070},
    {0x11073, 0x11074}, {0x1107F, 0x11081}, {0x110B3, 0x110B6}, {0x110B9, 0x110BA},
    {0x110C2, 0x110C2}, {0x11100, 0x11102}, {0x11127, 0x1112B}, {0x1112D, 0x11134},
    {0x11173, 0x11173}, {0x11180, 0x11181}, {0x111B6, 0x111BE}, {0x111C9, 0x111CC},
    {0x111CF, 0x111CF}, {0x1122F, 0x11231}, {0x11234, 0x11234}, {0x11236, 0x11237},
    {0x1123E, 0x1123E}, {0x112DF, 0x112DF}, {0x112E3, 0x112EA}, {0x11300, 0x11301},
    {0x1133B, 0x1133C}, {0x11340, 0x11340}, {0x11366, 0x1136C}, {0x11370, 0x11374},
    {0x11438, 0x1143F}, {0x11442, 0x11444}, {0x11446, 0x11446}, {0x1145E, 0x1145E},
    {0x114B3, 0x114B8}, {0x114BA, 0x114BA}, {0x114BF, 0x114C0}, {0x114C2, 0x114C3},
    {0x115B2, 0x115B5}, {0x115BC, 0x115BD}, {0x115BF, 0x115C0}, {0x115DC, 0x115DD},
    {0x11633, 0x1163A}, {0x1163D, 0x1163D}, {0x1163F, 0x11640}, {0x116AB, 0x116AB},
    {0x116AD, 0x116AD}, {0x116B0, 0x116B5}, {0x116B7, 0x116B7}, {0x1171D, 0x1171F},
    {0x11722, 0x11725}, {0x11727, 0x1172B}, {0x1182F, 0x11837}, {0x11839, 0x1183A},
    {0x1193B, 0x1193C}, {0x1193E, 0x1193E}, {0x11943, 0x11943}, {0x119D4, 0x119D7},
    {0x119DA, 0x119DB}, {0x119E0, 0x119E0}, {0x11A01, 0x11A0A}, {0x11A33, 0x11A38},
    {0x11A3B, 0x11A3E}, {0x11A47, 0x11A47}, {0x11A51, 0x11A56}, {0x11A59, 0x11A5B},
    {0x11A8A, 0x11A96}, {0x11A98, 0x11A99}, {0x11C30, 0x11C36}, {0x11C38, 0x11C3D},
    {0x11C3F, 0x11C3F}, {0x11C92, 0x11CA7}, {0x11CAA, 0x11CB0}, {0x11CB2, 0x11CB3},
    {0x11CB5, 0x11CB6}, {0x11D31, 0x11D36}, {0x11D3A, 0x11D3A}, {0x11D3C, 0x11D3D},
    {0x11D3F, 0x11D45}, {0x11D47, 0x11D47}, {0x11D90, 0x11D91}, {0x11D95, 0x11D95},
    {0x11D97, 0x11D97}, {0x11EF3, 0x11EF4}, {0x16AF0, 0x16AF4}, {0x16B30, 0x16B36},
    {0x16F4F, 0x16F4F}, {0x16F8F, 0x16F92}, {0x16FE4, 0x16FE4}, {0x1BC9D, 0x1BC9E},
    {0x1CF00, 0x1CF2D}, {0x1CF30, 0x1CF46}, {0x1D167, 0x1D169}, {0x1D17B, 0x1D182},
    {0x1D185, 0x1D18B}, {0x1D1AA, 0x1D1AD}, {0x1D242, 0x1D244}, {0x1DA00, 0x1DA36},
    {0x1DA3B, 0x1DA6C}, {0x1DA75, 0x1DA75}, {0x1DA84, 0x1DA84}, {0x1DA9B, 0x1DA9F},
    {0x1DAA1, 0x1DAAF}, {0x1E000, 0x1E006}, {0x1E008, 0x1E018}, {0x1E01B, 0x1E021},
    {0x1E023, 0x1E024}, {0x1E026, 0x1E02A}, {0x1E130, 0x1E136}, {0x1E2AE, 0x1E2AE},
    {0x1E2EC, 0x1E2EF}, {0x1E8D0, 0x1E8D6}, {0x1E944, 0x1E94A}, {0xE0100, 0xE01EF},
};
// Single-character lowercase mappings (Python's str.lower): 181 runs {first, last, delta, step}.
inline constexpr lower_run lower_runs[] = {
    {0x41, 0x5A, 32, 1}, {0xC0, 0xD6, 32, 1}, {0xD8, 0xDE, 32, 1}, {0x100, 0x12E, 1, 2},
    {0x132, 0x136, 1, 2}, {0x139, 0x147, 1, 2}, {0x14A, 0x176, 1, 2}, {0x178, 0x178, -121, 1},
    {0x179, 0x17D, 1, 2}, {0x181, 0x181, 210, 1}, {0x182, 0x184, 1, 2}, {0x186, 0x186, 206, 1},
    {0x187, 0x187, 1, 1}, {0x189, 0x18A, 205, 1}, {0x18B, 0x18B, 1, 1}, {0x18E, 0x18E, 79, 1},
    {0x18F, 0x18F, 202, 1}, {0x190, 0x190, 203, 1}, {0x191, 0x191, 1, 1}, {0x193, 0x193, 205, 1},
    {0x194, 0x194, 207, 1}, {0x196, 0x196, 211, 1}, {0x197, 0x197, 209, 1}, {0x198, 0x198, 1, 1},
    {0x19C, 0x19C, 211, 1}, {0x19D, 0x19D, 213, 1}, {0x19F, 0x19F, 214, 1}, {0x1A0, 0x1A4, 1, 2},
    {0x1A6, 0x1A6, 218, 1}, {0x1A7, 0x1A7, 1, 1}, {0x1A9, 0x1A9, 218, 1}, {0x1AC, 0x1AC, 1, 1},
    {0x1AE, 0x1AE, 218, 1}, {0x1AF, 0x1AF, 1, 1}, {0x1B1, 0x1B2, 217, 1}, {0x1B3, 0x1B5, 1, 2},
    {0x1B7, 0x1B7, 219, 1}, {0x1B8, 0x1B8, 1, 1}, {0x1BC, 0x1BC, 1, 1}, {0x1C4, 0x1C4, 2, 1},
    {0x1C5, 0x1C5, 1, 1}, {0x1C7, 0x1C7, 2, 1}, {0x1C8, 0x1C8, 1, 1}, {0x1CA, 0x1CA, 2, 1},
    {0x1CB, 0x1DB, 1, 2}, {0x1DE, 0x1EE, 1, 2}, {0x1F1, 0x1F1, 2, 1}, {0x1F2, 0x1F4, 1, 2},
    {0x1F6, 0x1F6, -97, 1}, {0x1F7, 0x1F7, -56, 1}, {0x1F8, 0x21E, 1, 2}, {0x220, 0x220, -130, 1},
    {0x222, 0x232, 1, 2}, {0x23A, 0x23A, 10795, 1}, {0x23B, 0x23B, 1, 1}, {0x23D, 0x23D, -163, 1},
    {0x23E, 0x23E, 10792, 1}, {0x241, 0x241, 1, 1}, {0x243, 0x243, -195, 1}, {0x244, 0x244, 69, 1},
    {0x245, 0x245, 71, 1}, {0x246, 0x24E, 1, 2}, {0x370, 0x372, 1, 2}, {0x376, 0x376, 1, 1},
    {0x37F, 0x37F, 116, 1}, {0x386, 0x386, 38, 1}, {0x388, 0x38A, 37, 1}, {0x38C, 0x38C, 64, 1},
    {0x38E, 0x38F, 63, 1}, {0x391, 0x3A1, 32, 1}, {0x3A3, 0x3AB, 32, 1}, {0x3CF, 0x3CF, 8, 1},
    {0x3D8, 0x3EE, 1, 2}, {0x3F4, 0x3F4, -60, 1}, {0x3F7, 0x3F7, 1, 1}, {0x3F9, 0x3F9, -7, 1},
    {0x3FA, 0x3FA, 1, 1}, {0x3FD, 0x3FF, -130, 1}, {0x400, 0x40F, 80, 1}, {0x410, 0x42F, 32, 1},
    {0x460, 0x480, 1, 2}, {0x48A, 0x4BE, 1, 2}, {0x4C0, 0x4C0, 15, 1}, {0x4C1, 0x4CD, 1, 2},
    {0x4D0, 0x52E, 1, 2}, {0x531, 0x556, 48, 1}, {0x10A0, 0x10C5, 7264, 1},
    {0x10C7, 0x10C7, 7264, 1}, {0x10CD, 0x10CD, 7264, 1}, {0x13A0, 0x13EF, 38864, 1},
    {0x13F0, 0x13F5, 8, 1}, {0x1C90, 0x1CBA, -3008, 1}, {0x1CBD, 0x1CBF, -3008, 1},
    {0x1E00, 0x1E94, 1, 2}, {0x1E9E, 0x1E9E, -7615, 1}, {0x1EA0, 0x1EFE, 1, 2},
    {0x1F08, 0x1F0F, -8, 1}, {0x1F18, 0x1F1D, -8, 1}, {0x1F28, 0x1F2F, -8, 1},
    {0x1F38, 0x1F3F, -8, 1}, {0x1F48, 0x1F4D, -8, 1}, {0x1F59, 0x1F5F, -8, 2},
    {0x1F68, 0x1F6F, -8, 1}, {0x1F88, 0x1F8F, -8, 1}, {0x1F98, 0x1F9F, -8, 1},
    {0x1FA8, 0x1FAF, -8, 1}, {0x1FB8, 0x1FB9, -8, 1}, {0x1FBA, 0x1FBB, -74, 1},
    {0x1FBC, 0x1FBC, -9, 1}, {0x1FC8, 0x1FCB, -86, 1}, {0x1FCC, 0x1FCC, -9, 1},
    {0x1FD8, 0x1FD9, -8, 1}, {0x1FDA, 0x1FDB, -100, 1}, {0x1FE8, 0x1FE9, -8, 1},
    {0x1FEA, 0x1FEB, -112, 1}, {0x1FEC, 0x1FEC, -7, 1}, {0x1FF8, 0x1FF9, -128, 1},
    {0x1FFA, 0x1FFB, -126, 1}, {0x1FFC, 0x1FFC, -9, 1}, {0x2126, 0x2126, -7517, 1},
    {0x212A, 0x212A, -8383, 1}, {0x212B, 0x212B, -8262, 1}, {0x2132, 0x2132, 28, 1},
    {0x2160, 0x216F, 16, 1}, {0x2183, 0x2183, 1, 1}, {0x24B6, 0x24CF, 26, 1},
    {0x2C00, 0x2C2F, 48, 1}, {0x2C60, 0x2C60, 1, 1}, {0x2C62, 0x2C62, -10743, 1},
    {0x2C63, 0x2C63, -3814, 1}, {0x2C64, 0x2C64, -10727, 1}, {0x2C67, 0x2C6B, 1, 2},
    {0x2C6D, 0x2C6D, -10780, 1}, {0x2C6E, 0x2C6E, -10749, 1}, {0x2C6F, 0x2C6F, -10783, 1},
    {0x2C70, 0x2C70, -10782, 1}, {0x2C72, 0x2C72, 1, 1}, {0x2C75, 0x2C75, 1, 1},
    {0x2C7E, 0x2C7F, -10815, 1}, {0x2C80, 0x2CE2, 1, 2}, {0x2CEB, 0x2CED, 1, 2},
    {0x2CF2, 0x2CF2, 1, 1}, {0xA640, 0xA66C, 1, 2}, {0xA680, 0xA69A, 1, 2}, {0xA722, 0xA72E, 1, 2},
    {0xA732, 0xA76E, 1, 2}, {0xA779, 0xA77B, 1, 2}, {0xA77D, 0xA77D, -35332, 1},
    {0xA77E, 0xA786, 1, 2}, {0xA78B, 0xA78B, 1, 1}, {0xA78D, 0xA78D, -42280, 1},
    {0xA790, 0xA792, 1, 2}, {0xA796, 0xA7A8, 1, 2}, {0xA7AA, 0xA7AA, -42308, 1},
    {0xA7AB, 0xA7AB, -42319, 1}, {0xA7AC, 0xA7AC, -42315, 1}, {0xA7AD, 0xA7AD, -42305, 1},
    {0xA7AE, 0xA7AE, -42308, 1}, {0xA7B0, 0xA7B0, -42258, 1}, {0xA7B1, 0xA7B1, -42282, 1},
    {0xA7B2, 0xA7B2, -42261, 1}, {0xA7B3, 0xA7B3, 928, 1}, {0xA7B4, 0xA7C2, 1, 2},
    {0xA7C4, 0xA7C4, -48, 1}, {0xA7C5, 0xA7C5, -42307, 1}, {0xA7C6, 0xA7C6, -35384, 1},
    {0xA7C7, 0xA7C9, 1, 2}, {0xA7D0, 0xA7D0, 1, 1}, {0xA7D6, 0xA7D8, 1, 2}, {0xA7F5, 0xA7F5, 1, 1},
    {0xFF21, 0xFF3A, 32, 1}, {0x10400, 0x10427, 40, 1}, {0x104B0, 0x104D3, 40, 1},
    {0x10570, 0x1057A, 39, 1}, {0x1057C, 0x1058A, 39, 1}, {0x1058C, 0x10592, 39, 1},
    {0x10594, 0x10595, 39, 1}, {0x10C80, 0x10CB2, 64, 1}, {0x118A0, 0x118BF, 32, 1},
    {0x16E40, 0x16E5F, 32, 1}, {0x1E900, 0x1E921, 34, 1},
};
// U+00C0..U+024F: the ASCII letter each decomposes to, '.' none, '*' see decompositions.
inline constexpr std::string_view latin_c0 =
    "AAAAAA.CEEEEIIII.NOOOOO..UUUUY..aaaaaa.ceeeeiiii.nooooo..uuuuy.y"
    "AaAaAaCcCcCcCcDd..EeEeEeEeEeGgGgGgGgHh..IiIiIiIiI...JjKk.LlLlLl."
    "...NnNnNn...OoOoOo..RrRrRrSsSsSsSsTtTt..UuUuUuUuUuUuWwYyYZzZzZz."
    "................................Oo.............Uu..............."
    ".............AaIiOoUuUuUuUuUu.AaAa**..GgKkOoOo**j...Gg..NnAa****"
    "AaAaEeEeIiIiOoOoRrRrUuUuSsTt..Hh......AaEeOoOoOoOoYy............"
    "................";
// U+1E00..U+1EFF: the ASCII letter each decomposes to, '.' none, '*' see decompositions.
inline constexpr std::string_view latin_1e00 =
    "AaBbBbBbCcDdDdDdDdDdEeEeEeEeEeFfGgHhHhHhHhHhIiIiKkKkKkLlLlLlLlMm"
    "MmMmNnNnNnNnOoOoOoOoPpPpRrRrRrRrSsSsSsSsSsTtTtTtTtUuUuUuUuUuVvVv"
    "WwWwWwWwWwXxXxYyZzZzZzhtwy.*....AaAaAaAaAaAaAaAaAaAaAaAaEeEeEeEe"
    "EeEeEeEeIiIiOoOoOoOoOoOoOoOoOoOoOoOoUuUuUuUuUuUuUuYyYyYyYy......";
// Other single-character bases: Latin with a non-ASCII base, Greek, Cyrillic, kana: 145.
inline constexpr code_range decompositions[] = {  // {code point, base}
    {0x1E2, 0xC6}, {0x1E3, 0xE6}, {0x1EE, 0x1B7}, {0x1EF, 0x292}, {0x1FC, 0xC6}, {0x1FD, 0xE6},
    {0x1FE, 0xD8}, {0x1FF, 0xF8}, {0x374, 0x2B9}, {0x37E, 0x3B}, {0x385, 0xA8}, {0x386, 0x391},
    {0x387, 0xB7}, {0x388, 0x395}, {0x389, 0x397}, {0x38A, 0x399}, {0x38C, 0x39F}, {0x38E, 0x3A5},
    {0x38F, 0x3A9}, {0x390, 0x3B9}, {0x3AA, 0x399}, {0x3AB, 0x3A5}, {0x3AC, 0x3B1}, {0x3AD, 0x3B5},
    {0x3AE, 0x3B7}, {0x3AF, 0x3B9}, {0x3B0, 0x3C5}, {0x3CA, 0x3B9}, {0x3CB, 0x3C5}, {0x3CC, 0x3BF},
    {0x3CD, 0x3C5}, {0x3CE, 0x3C9}, {0x3D3, 0x3D2}, {0x3D4, 0x3D2}, {0x400, 0x415}, {0x401, 0x415},
    {0x403, 0x413}, {0x407, 0x406}, {0x40C, 0x41A}, {0x40D, 0x418}, {0x40E, 0x423}, {0x419, 0x418},
    {0x439, 0x438}, {0x450, 0x435}, {0x451, 0x435}, {0x453, 0x433}, {0x457, 0x456}, {0x45C, 0x43A},
    {0x45D, 0x438}, {0x45E, 0x443}, {0x476, 0x474}, {0x477, 0x475}, {0x4C1, 0x416}, {0x4C2, 0x436},
    {0x4D0, 0x410}, {0x4D1, 0x430}, {0x4D2, 0x410}, {0x4D3, 0x430}, {0x4D6, 0x415}, {0x4D7, 0x435},
    {0x4DA, 0x4D8}, {0x4DB, 0x4D9}, {0x4DC, 0x416}, {0x4DD, 0x436}, {0x4DE, 0x417}, {0x4DF, 0x437},
    {0x4E2, 0x418}, {0x4E3, 0x438}, {0x4E4, 0x418}, {0x4E5, 0x438}, {0x4E6, 0x41E}, {0x4E7, 0x43E},
    {0x4EA, 0x4E8}, {0x4EB, 0x4E9}, {0x4EC, 0x42D}, {0x4ED, 0x44D}, {0x4EE, 0x423}, {0x4EF, 0x443},
    {0x4F0, 0x423}, {0x4F1, 0x443}, {0x4F2, 0x423}, {0x4F3, 0x443}, {0x4F4, 0x427}, {0x4F5, 0x447},
    {0x4F8, 0x42B}, {0x4F9, 0x44B}, {0x1E9B, 0x17F}, {0x304C, 0x304B}, {0x304E, 0x304D},
    {0x3050, 0x304F}, {0x3052, 0x3051}, {0x3054, 0x3053}, {0x3056, 0x3055}, {0x3058, 0x3057},
    {0x305A, 0x3059}, {0x305C, 0x305B}, {0x305E, 0x305D}, {0x3060, 0x305F}, {0x3062, 0x3061},
    {0x3065, 0x3064}, {0x3067, 0x3066}, {0x3069, 0x3068}, {0x3070, 0x306F}, {0x3071, 0x306F},
    {0x3073, 0x3072}, {0x3074, 0x3072}, {0x3076, 0x3075}, {0x3077, 0x3075}, {0x3079, 0x3078},
    {0x307A, 0x3078}, {0x307C, 0x307B}, {0x307D, 0x307B}, {0x3094, 0x3046}, {0x309E, 0x309D},
    {0x30AC, 0x30AB}, {0x30AE, 0x30AD}, {0x30B0, 0x30AF}, {0x30B2, 0x30B1}, {0x30B4, 0x30B3},
    {0x30B6, 0x30B5}, {0x30B8, 0x30B7}, {0x30BA, 0x30B9}, {0x30BC, 0x30BB}, {0x30BE, 0x30BD},
    {0x30C0, 0x30BF}, {0x30C2, 0x30C1}, {0x30C5, 0x30C4}, {0x30C7, 0x30C6}, {0x30C9, 0x30C8},
    {0x30D0, 0x30CF}, {0x30D1, 0x30CF}, {0x30D3, 0x30D2}, {0x30D4, 0x30D2}, {0x30D6, 0x30D5},
    {0x30D7, 0x30D5}, {0x30D9, 0x30D8}, {0x30DA, 0x30D8}, {0x30DC, 0x30DB}, {0x30DD, 0x30DB},
    {0x30F4, 0x30A6}, {0x30F7, 0x30EF}, {0x30F8, 0x30F0}, {0x30F9, 0x30F1}, {0x30FA, 0x30F2},
    {0x30FE, 0x30FD},
};

inline bool in_ranges(std::span<const code_range> table, char32_t c) noexcept {
    const auto it = std::lower_bound(table.begin(), table.end(), c,
                                     [](const code_range& r, char32_t v) { return r.last < v; });
    return it != table.end() && it->first <= c;
}

/// One code point from s at i (advanced past it); a byte that does not start a valid UTF-8
/// sequence (overlong, surrogate, over U+10FFFF, truncated) gives U+FFFD and advances by one.
inline char32_t next_code_point(std::string_view s, std::size_t& i) noexcept {
    const auto b0 = static_cast<unsigned char>(s[i]);
    if (b0 < 0x80) {
        ++i;
        return b0;
    }
    std::size_t n = 0;
    char32_t cp = 0, least = 0;
    if (b0 >= 0xC2 && b0 <= 0xDF) n = 1, cp = b0 & 0x1Fu, least = 0x80;
    else if (b0 >= 0xE0 && b0 <= 0xEF) n = 2, cp = b0 & 0x0Fu, least = 0x800;
    else if (b0 >= 0xF0 && b0 <= 0xF4) n = 3, cp = b0 & 0x07u, least = 0x10000;
    else {
        ++i;
        return 0xFFFD;
    }
    if (s.size() - i <= n) {
        ++i;
        return 0xFFFD;
    }
    for (std::size_t k = 1; k <= n; ++k) {
        const auto b = static_cast<unsigned char>(s[i + k]);
        if ((b & 0xC0u) != 0x80u) {
            ++i;
            return 0xFFFD;
        }
        cp = cp << 6 | (b & 0x3Fu);
    }
    if (cp < least || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
        ++i;
        return 0xFFFD;
    }
    i += n + 1;
    return cp;
}

inline bool valid_utf8(std::string_view s) noexcept {
    for (std::size_t i = 0; i < s.size();) {
        const std::size_t at = i;
        if (next_code_point(s, i) == 0xFFFD && s.substr(at, 3) != "\xEF\xBF\xBD") return false;
    }
    return true;
}

/// Writes c as UTF-8 (c a valid code point); returns the bytes written (1 to 4).
inline std::size_t put_utf8(char32_t c, char* out) noexcept {
    if (c < 0x80) {
        out[0] = char(c);
        return 1;
    }
    if (c < 0x800) {
        out[0] = char(0xC0 | (c >> 6));
        out[1] = char(0x80 | (c & 0x3F));
        return 2;
    }
    if (c < 0x10000) {
        out[0] = char(0xE0 | (c >> 12));
        out[1] = char(0x80 | ((c >> 6) & 0x3F));
        out[2] = char(0x80 | (c & 0x3F));
        return 3;
    }
    out[0] = char(0xF0 | (c >> 18));
    out[1] = char(0x80 | ((c >> 12) & 0x3F));
    out[2] = char(0x80 | ((c >> 6) & 0x3F));
    out[3] = char(0x80 | (c & 0x3F));
    return 4;
}

/// HuggingFace's _is_control less the unassigned code points: Cc (but tab, newline, carriage
/// return), Cf, Co, and the noncharacters.
inline bool is_control(char32_t c) noexcept {
    if (c == '\t' || c == '\n' || c == '\r') return false;
    if (c < 0x20 || (c >= 0x7F && c <= 0x9F)) return true;
    static constexpr code_range format[] = {
        {0xAD, 0xAD},         {0x600, 0x605},       {0x61C, 0x61C},       {0x6DD, 0x6DD},
        {0x70F, 0x70F},       {0x890, 0x891},       {0x8E2, 0x8E2},       {0x180E, 0x180E},
        {0x200B, 0x200F},     {0x202A, 0x202E},     {0x2060, 0x2064},     {0x2066, 0x206F},
        {0xE000, 0xF8FF},     {0xFDD0, 0xFDEF},     {0xFEFF, 0xFEFF},     {0xFFF9, 0xFFFB},
        {0x110BD, 0x110BD},   {0x110CD, 0x110CD},   {0x13430, 0x13438},   {0x1BCA0, 0x1BCA3},
        {0x1D173, 0x1D17A},   {0xE0001, 0xE0001},   {0xE0020, 0xE007F},   {0xF0000, 0x10FFFF}};
    if ((c & 0xFFFEu) == 0xFFFEu) return true;  // U+xFFFE and U+xFFFF of every plane
    return in_ranges(format, c);
}

/// Space, tab, newline, carriage return, Zs; and the line and paragraph separators, which
/// Python's str.split (HuggingFace's whitespace_tokenize) splits at.
inline bool is_whitespace(char32_t c) noexcept {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == 0xA0 || c == 0x1680 ||
           (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F || c == 0x205F ||
           c == 0x3000;
}

/// HuggingFace's _is_chinese_char: the CJK ideographs (not kana or hangul).
inline bool is_cjk(char32_t c) noexcept {
    return (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x20000 && c <= 0x2A6DF) ||
           (c >= 0x2A700 && c <= 0x2B73F) || (c >= 0x2B740 && c <= 0x2B81F) || (c >= 0x2B820 && c <= 0x2CEAF) ||
           (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x2F800 && c <= 0x2FA1F);
}

/// ASCII symbols (33-47, 58-64, 91-96, 123-126, as HuggingFace) and Unicode P*.
inline bool is_punctuation(char32_t c) noexcept {
    if (c < 0x80) return (c >= 33 && c <= 47) || (c >= 58 && c <= 64) || (c >= 91 && c <= 96) || (c >= 123 && c <= 126);
    return in_ranges(punctuation, c);
}

inline bool is_nonspacing_mark(char32_t c) noexcept { return c >= 0x300 && in_ranges(nonspacing_marks, c); }

/// The single-character lowercase of c (U+0130 is handled by the caller).
inline char32_t to_lower(char32_t c) noexcept {
    if (c < 0x80) return c >= 'A' && c <= 'Z' ? c + 32 : c;
    const auto it = std::upper_bound(std::begin(lower_runs), std::end(lower_runs), c,
                                     [](char32_t v, const lower_run& r) { return v < r.first; });
    if (it == std::begin(lower_runs)) return c;
    const lower_run& r = *(it - 1);
    if (c > r.last || (c - r.first) % r.step != 0) return c;
    return char32_t(std::int64_t(c) + r.delta);
}

/// The base character NFD leaves of c once its marks are dropped (c itself when not covered).
inline char32_t base_letter(char32_t c) noexcept {
    char b = '.';
    if (c >= 0xC0 && c <= 0x24F) b = latin_c0[c - 0xC0];
    else if (c >= 0x1E00 && c <= 0x1EFF) b = latin_1e00[c - 0x1E00];
    else if (c < 0x370 || c > 0x30FF) return c;
    if (b != '.' && b != '*') return char32_t(b);
    if (b == '.' && c < 0x370) return c;
    const auto it = std::lower_bound(std::begin(decompositions), std::end(decompositions), c,
                                     [](const code_range& r, char32_t v) { return r.first < v; });
    return it != std::end(decompositions) && it->first == c ? it->last : c;
}

/// Lowercase and strip accents as the options say: up to 3 code points into out, their count.
inline std::size_t normalise(char32_t c, bool lowercase, bool strip, char32_t* out) noexcept {
    char32_t low[2] = {c, 0};
    std::size_t n = 1;
    if (lowercase) {
        if (c == 0x130) low[0] = 'i', low[1] = 0x307, n = 2;
        else low[0] = to_lower(c);
    }
    if (!strip) {
        std::copy(low, low + n, out);
        return n;
    }
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const char32_t x = low[i];
        if (is_nonspacing_mark(x)) continue;
        if (x >= 0xAC00 && x <= 0xD7A3) {  // a Hangul syllable: leading, vowel and trailing jamo
            const char32_t s = x - 0xAC00;
            out[m++] = 0x1100 + s / 588;
            out[m++] = 0x1161 + (s % 588) / 28;
            if (s % 28) out[m++] = 0x11A7 + s % 28;
            continue;
        }
        out[m++] = base_letter(x);
    }
    return m;
}

/// The parts one after another (messages built with += rather than "literal" + std::string, which
/// GCC 12 -Wrestrict misreports).
inline std::string concat(std::initializer_list<std::string_view> parts) {
    std::size_t n = 0;
    for (const auto part : parts) n += part.size();
    std::string out;
    out.reserve(n);
    for (const auto part : parts) out += part;
    return out;
}

inline std::uint64_t hash(std::string_view s) noexcept {  // FNV-1a
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (char ch : s) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001b3ull;
    return h;
}

}  // namespace wordpiece_detail

struct wordpiece_options {
    bool lowercase = true;      ///< uncased BERT (MiniLM, bert-base-uncased); false for cased vocabularies
    bool strip_accents = true;  ///< HuggingFace strips accents when it lowercases, unless told not to
    bool split_cjk = true;      ///< CJK ideographs as words of their own (tokenize_chinese_chars)
};

class wordpiece_tokenizer {
public:
    /// A longer word is one [UNK] (HuggingFace's max_input_chars_per_word).
    static constexpr std::size_t max_word_chars = 100;

    wordpiece_tokenizer() = default;

    /// Reads vocab.txt; errors name the file and line.
    static wordpiece_tokenizer load(const std::filesystem::path& path, const wordpiece_options& options = {}) {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw error(path.string(), std::string("cannot open: ") + std::strerror(errno));
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        return parse(bytes, path.string(), options);
    }

    /// A vocabulary held in memory (one token a line); `name` is what errors call it.
    static wordpiece_tokenizer parse(std::string_view text, const std::string& name = "<memory>",
                                     const wordpiece_options& options = {}) {
        wordpiece_tokenizer t;
        t.options_ = options;
        if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a byte-order mark
        std::vector<std::string_view> lines;
        for (std::size_t at = 0; at < text.size();) {
            std::size_t end = text.find('\n', at);
            if (end == std::string_view::npos) end = text.size();
            std::string_view line = text.substr(at, end - at);
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            lines.push_back(line);
            at = end + 1;
        }
        if (lines.empty()) throw error(name, "the vocabulary is empty (one token a line)");
        if (lines.size() > 0x7FFFFFFF) throw error(name, "over 2^31 tokens");
        t.begin_.reserve(lines.size() + 1);
        t.begin_.push_back(0);
        std::size_t initial = 0;
        for (std::size_t i = 0; i < lines.size(); ++i) {
            const std::string_view line = lines[i];
            if (line.empty()) throw error::at_line(name, i + 1, "empty line (one token a line)");
            if (line.find_first_of(" \t") != std::string_view::npos)
                throw error::at_line(name, i + 1, "a token with a space or tab (vocab.txt has one token a line)");
            if (!wordpiece_detail::valid_utf8(line)) throw error::at_line(name, i + 1, "not valid UTF-8");
            t.text_ += line;
            t.begin_.push_back(std::uint32_t(t.text_.size()));
            initial += !continuation(line);
        }
        if (t.text_.size() > 0xFFFFFFFFu) throw error(name, "over 4 GiB of tokens");
        t.initial_.slots.assign(table_size(initial), -1);
        t.continuation_.slots.assign(table_size(lines.size() - initial), -1);
        for (std::size_t i = 0; i < lines.size(); ++i) {
            const bool cont = continuation(lines[i]);
            table& tab = cont ? t.continuation_ : t.initial_;
            const std::string_view key = cont ? lines[i].substr(2) : lines[i];
            const std::int32_t first = t.lookup(tab, key, cont);
            if (first >= 0)
                throw error::at_line(name, i + 1,
                                     wordpiece_detail::concat({"duplicate token '", lines[i], "' (first on line ",
                                                               std::to_string(std::size_t(first) + 1), ")"}));
            t.insert(tab, key, std::int32_t(i));
            tab.longest = std::max(tab.longest, key.size());
        }
        const auto special = [&](const char* spelling, bool required) -> std::int32_t {
            const auto id = t.find(spelling);
            if (!id && required)
                throw error::at_line(name, lines.size(),
                                     wordpiece_detail::concat({"no ", spelling, " token in the vocabulary's ",
                                                               std::to_string(lines.size()), " lines"}));
            return id ? *id : -1;
        };
        t.pad_ = special("[PAD]", true);
        t.unk_ = special("[UNK]", true);
        t.cls_ = special("[CLS]", true);
        t.sep_ = special("[SEP]", true);
        t.mask_ = special("[MASK]", false);
        return t;
    }

    std::size_t size() const noexcept { return begin_.empty() ? 0 : begin_.size() - 1; }
    bool empty() const noexcept { return size() == 0; }
    const wordpiece_options& options() const noexcept { return options_; }
    std::int32_t pad_id() const noexcept { return pad_; }
    std::int32_t unk_id() const noexcept { return unk_; }
    std::int32_t cls_id() const noexcept { return cls_; }
    std::int32_t sep_id() const noexcept { return sep_; }
    /// -1 when the vocabulary has no [MASK].
    std::int32_t mask_id() const noexcept { return mask_; }

    /// The id of a token as vocab.txt spells it ("walk", "##ing").
    std::optional<std::int32_t> find(std::string_view spelling) const noexcept {
        const bool cont = continuation(spelling);
        const std::int32_t id = lookup(cont ? continuation_ : initial_, cont ? spelling.substr(2) : spelling, cont);
        if (id < 0) return std::nullopt;
        return id;
    }
    /// The spelling of a token id; empty for an id outside the vocabulary.
    std::string_view spelling(std::int32_t id) const noexcept {
        if (id < 0 || std::size_t(id) >= size()) return {};
        return std::string_view(text_).substr(begin_[std::size_t(id)], begin_[std::size_t(id) + 1] - begin_[std::size_t(id)]);
    }

    /// Calls f(word) for each word of the basic tokenization (steps 1 to 4: cleaned, lowercased,
    /// stripped, split at whitespace, punctuation and CJK ideographs), a std::string_view of UTF-8,
    /// and f(word) with an empty view for a word over max_word_chars code points; f returns false
    /// to stop. Returns false when f stopped it.
    template <class F>
    bool for_each_word(std::string_view text, F&& f) const {
        return words_of(text, [&](const word_buffer& w) { return f(w.view()); });
    }

    /// The words of the basic tokenization (tests and tools; allocates).
    std::vector<std::string> words(std::string_view text) const {
        std::vector<std::string> out;
        for_each_word(text, [&](std::string_view w) {
            out.emplace_back(w);
            return true;
        });
        return out;
    }

    /// The word pieces of a text, without [CLS] and [SEP], into out: as many as fit, the count.
    std::size_t pieces(std::string_view text, std::span<std::int32_t> out) const noexcept {
        std::size_t n = 0;
        if (out.empty() || empty()) return 0;
        words_of(text, [&](const word_buffer& w) {
            std::int32_t sub[max_word_chars];
            std::size_t count = 0;
            if (w.chars <= max_word_chars && split(w, sub, count)) {
                for (std::size_t i = 0; i < count && n < out.size(); ++i) out[n++] = sub[i];
            } else {
                out[n++] = unk_;
            }
            return n < out.size();
        });
        return n;
    }

    /// [CLS], the word pieces, [SEP] into out, the pieces truncated to out.size() - 2; the count
    /// (0 when out has room for fewer than 2 ids or the tokenizer is empty).
    std::size_t encode(std::string_view text, std::span<std::int32_t> out) const noexcept {
        if (out.size() < 2 || empty()) return 0;
        const std::size_t n = pieces(text, out.subspan(1, out.size() - 2));
        out[0] = cls_;
        out[n + 1] = sep_;
        return n + 2;
    }
    /// The same into a new vector of at most max_length ids.
    std::vector<std::int32_t> encode(std::string_view text, std::size_t max_length = 512) const {
        std::vector<std::int32_t> ids(std::max<std::size_t>(max_length, 2));
        ids.resize(encode(text, std::span<std::int32_t>(ids)));
        return ids;
    }

    /// The spellings of the word pieces of a text ("walk", "##ing"), without [CLS] and [SEP].
    std::vector<std::string> tokenize(std::string_view text, std::size_t max_pieces = 4096) const {
        std::vector<std::int32_t> ids(max_pieces);
        ids.resize(pieces(text, std::span<std::int32_t>(ids)));
        std::vector<std::string> out;
        for (std::int32_t id : ids) out.emplace_back(spelling(id));
        return out;
    }

private:
    struct table {
        std::vector<std::int32_t> slots;  // ids, -1 empty; open addressing, a power of two
        std::size_t longest = 0;          // bytes of the longest key
    };
    struct word_buffer {
        char bytes[4 * max_word_chars];
        std::uint16_t bounds[max_word_chars + 1];  // byte offsets of the code points kept
        std::size_t chars = 0;                     // code points seen (more than are kept when too long)
        std::string_view view() const noexcept {
            return chars > max_word_chars ? std::string_view() : std::string_view(bytes, bounds[chars]);
        }
    };

    static bool continuation(std::string_view s) noexcept { return s.size() > 2 && s[0] == '#' && s[1] == '#'; }
    static std::size_t table_size(std::size_t n) noexcept {
        std::size_t cap = 16;
        while (cap < 2 * n) cap *= 2;
        return cap;
    }
    std::string_view key_of(std::int32_t id, bool cont) const noexcept {
        const std::string_view s = spelling(id);
        return cont ? s.substr(2) : s;
    }
    std::int32_t lookup(const table& tab, std::string_view key, bool cont) const noexcept {
        if (tab.slots.empty() || key.size() > tab.longest) return -1;
        const std::size_t mask = tab.slots.size() - 1;
        for (std::size_t h = std::size_t(wordpiece_detail::hash(key)) & mask;; h = (h + 1) & mask) {
            const std::int32_t id = tab.slots[h];
            if (id < 0) return -1;
            if (key_of(id, cont) == key) return id;
        }
    }
    void insert(table& tab, std::string_view key, std::int32_t id) const {
        const std::size_t mask = tab.slots.size() - 1;
        std::size_t h = std::size_t(wordpiece_detail::hash(key)) & mask;
        while (tab.slots[h] >= 0) h = (h + 1) & mask;
        tab.slots[h] = id;
    }

    /// Greedy longest-match-first WordPiece of one word (at most max_word_chars code points) into
    /// sub; false when some part of it matches no piece.
    bool split(const word_buffer& w, std::int32_t* sub, std::size_t& count) const noexcept {
        const std::string_view bytes(w.bytes, w.bounds[w.chars]);
        for (std::size_t start = 0; start < w.chars;) {
            const bool cont = start > 0;
            const table& tab = cont ? continuation_ : initial_;
            std::int32_t id = -1;
            std::size_t end = w.chars;
            for (; end > start; --end) {
                const std::size_t len = std::size_t(w.bounds[end] - w.bounds[start]);
                if (len > tab.longest) continue;
                id = lookup(tab, bytes.substr(w.bounds[start], len), cont);
                if (id >= 0) break;
            }
            if (id < 0) return false;
            sub[count++] = id;
            start = end;
        }
        return true;
    }

    /// Steps 1 to 4: calls f(word_buffer) for each word; f returns false to stop.
    template <class F>
    bool words_of(std::string_view text, F&& f) const {
        using namespace wordpiece_detail;
        word_buffer w;
        w.bounds[0] = 0;
        const auto flush = [&]() -> bool {
            if (w.chars == 0) return true;
            const bool go = f(static_cast<const word_buffer&>(w));
            w.chars = 0;
            return go;
        };
        const auto push = [&](char32_t c) {
            if (w.chars < max_word_chars) {
                const std::size_t at = w.bounds[w.chars];
                w.bounds[w.chars + 1] = std::uint16_t(at + put_utf8(c, w.bytes + at));
            }
            ++w.chars;
        };
        for (std::size_t i = 0; i < text.size();) {
            const char32_t c = next_code_point(text, i);
            if (c == 0 || c == 0xFFFD || is_control(c)) continue;
            if (is_whitespace(c)) {
                if (!flush()) return false;
                continue;
            }
            if (options_.split_cjk && is_cjk(c)) {
                if (!flush()) return false;
                push(c);
                if (!flush()) return false;
                continue;
            }
            char32_t norm[3];
            const std::size_t n = normalise(c, options_.lowercase, options_.strip_accents, norm);
            for (std::size_t k = 0; k < n; ++k) {
                if (is_punctuation(norm[k])) {
                    if (!flush()) return false;
                    push(norm[k]);
                    if (!flush()) return false;
                } else {
                    push(norm[k]);
                }
            }
        }
        return flush();
    }

    wordpiece_options options_;
    std::string text_;                 // every token's spelling, one after another
    std::vector<std::uint32_t> begin_;  // token i is text_[begin_[i], begin_[i + 1])
    table initial_, continuation_;     // pieces that start a word; "##" pieces, keyed without the ##
    std::int32_t pad_ = -1, unk_ = -1, cls_ = -1, sep_ = -1, mask_ = -1;
};

}  // namespace s2m
