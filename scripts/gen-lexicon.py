#!/usr/bin/env python3
"""Builds data/lexicon.s2mlex, story2motion's compact lexicon, from WordNet 3.0.

    scripts/gen-lexicon.py [WORDNET_DIR] [--out FILE] [--only WORD,WORD,...] [--fixtures DIR]

WORDNET_DIR defaults to /usr/share/wordnet (Debian's wordnet-base). Standard library only; the output
is a pure function of the input files (same bytes on every run).

What is kept: every synset of every part of speech with its lemmas (lowercased, multiword lemmas with
underscores, the adjective markers "(a)", "(p)", "(ip)" dropped), each lemma's sense number (its rank
in index.POS) and tag count (cntlist.rev, 0 where absent), the lexicographer file, and the relations a
text pipeline uses: hypernyms and instance hypernyms (hyponyms are their inverse and are rebuilt on
load), similar-to and also-see (adjectives), pertainyms ("slowly" -> "slow", "musical" -> "music"),
antonyms, derivationally related forms, entailments, causes and verb groups. The four exception lists
(verb.exc, noun.exc, adj.exc, adv.exc) are kept for irregular forms; the reader applies WordNet's
detachment rules (morph.c) for regular ones. Glosses, example sentences, verb frames, meronyms and
domain pointers are dropped.

Why a small binary format and not text: with all nouns (places and objects resolve through them) the
data is 151k distinct strings, 207k word senses and 163k links. As lines of text with decimal
references that is an estimated 4 MB, over the 3 MB budget; as sorted, front-coded strings and LEB128 varints
(with symmetric links stored once) it is 2.3 MB, loads without number parsing, and a CRC-32 catches
corruption. Errors still point exactly at the problem, as a byte offset (`lexicon.s2mlex@1234: ...`),
like the project's other binary file (.s2mdb).

Layout (little-endian; the reader is include/s2m/text/lexicon.hpp, which documents the same):

    header   32 bytes: magic "S2MLX\\r\\n\\x1a" | version u32 = 1 | reserved u32 = 0 |
             payload size u64 | CRC-32 (zlib's) of the payload u32 | reserved u32 = 0
    payload  sections, each: tag (4 ASCII) | size u32 | data. Unknown tags are skipped.
    INFO     UTF-8 text: source, license, command
    WORD     n, their total length, then n strings sorted bytewise, front-coded: a byte
             shared * 16 + suffix length (shared < 15, suffix < 16) or 0xFF, varint shared, varint
             suffix length; the suffix. Lemmas and the inflected forms of the exception lists.
    SYNS     n, then runs of synsets of one lexicographer file (which gives the part of speech), in
             part-of-speech order (noun, verb, adjective, adverb): file byte, varint run length, then
             per synset varint (word count - 1) | satellite << 5 | link count << 6; per word varint
             word id << 2 | has tag count << 1 | has sense number, [sense number], [tag count]; per
             link a kind byte (+0x80 lexical), the target as a zigzag delta from this synset's id,
             and for lexical links varint (source word - 1) * 32 + (target word - 1). Sense numbers
             are stored only for a word whose sense order (in one part of speech) is not synset
             order. Symmetric relations (similar to, antonym, derivation, verb group) are stored in
             one direction; the reader rebuilds the other, and the hyponyms.
    EXCP     n, then entries sorted by (word, pos): word id as a delta from the previous entry's,
             pos byte, base count, base word ids.
    DEFS     (optional) n, then per entry, by increasing synset id: the id as a delta from the previous
             entry's (the first: from 0), the length, the ASCII text: the definitions of the verb
             synsets (a gloss up to its first example), which manner words live in ("stroll": "walk
             leisurely and with no apparent aim"). About 0.6 MB; the test fixtures leave it out.
All counts and ids are unsigned LEB128 varints.

--only keeps the synsets of the given words, their pertainyms and antonyms, and the hypernyms of those
(sense numbers renumbered): a tiny lexicon for tests. --fixtures DIR writes tests/fixtures/lexicon/:
such a tiny lexicon, malformed variants of it, and expected-errors.txt with the byte offset and
message each variant must give (computed here, where the defects are made).
"""

import argparse
import os
import re
import struct
import sys
import zlib

MAGIC = b"S2MLX\r\n\x1a"
VERSION = 1
HEADER_SIZE = 32

POS_FILES = ["noun", "verb", "adj", "adv"]  # part of speech numbers 0..3, the reader's order
SS_TYPE_POS = {"n": 0, "v": 1, "a": 2, "s": 2, "r": 3}
SS_TYPE_NUM = {"n": 1, "v": 2, "a": 3, "s": 5, "r": 4}  # sense-key ss_type

# Relation kinds, as the reader numbers them. 2 and 3 (hyponym, instance hyponym) are rebuilt on load.
KIND = {"@": 0, "@i": 1, "&": 4, "^": 5, "\\": 6, "!": 7, "+": 8, "*": 9, ">": 10, "$": 11}
HYPERNYM_KINDS = (0, 1)

ADJ_MARKER = re.compile(r"\((a|p|ip)\)$")


def varint(n):
    assert n >= 0
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def zigzag(n):
    return (n << 1) if n >= 0 else ((-n << 1) - 1)


def norm_word(w):
    return ADJ_MARKER.sub("", w).lower()


class Synset:
    __slots__ = ("key", "pos", "satellite", "lexfile", "words", "lex_ids", "position_map", "ptrs",
                 "raw_first", "raw_first_lexid", "senses", "tags", "id", "definition")


def read_wordnet(wn):
    """Synsets (in data-file order, noun, verb, adj, adv), their index and the exception lists."""
    synsets = []
    by_key = {}
    for p, name in enumerate(POS_FILES):
        with open(os.path.join(wn, "data." + name), encoding="ascii") as f:
            for line in f:
                if line.startswith("  "):
                    continue  # license header
                head_part, _, gloss = line.partition(" | ")
                fields = head_part.split()
                s = Synset()
                # The definition: the gloss up to its first quoted example.
                s.definition = gloss.split('"', 1)[0].strip().rstrip(";").strip()
                off, s.lexfile, ss_type = fields[0], int(fields[1]), fields[2]
                s.key = (p, int(off))
                s.pos = p
                s.satellite = ss_type == "s"
                n = int(fields[3], 16)
                s.words, s.lex_ids, s.position_map = [], [], []
                for i in range(n):
                    w, lex_id = norm_word(fields[4 + 2 * i]), int(fields[5 + 2 * i], 16)
                    if w in s.words:  # "Mass" and "mass" in one synset: one lemma
                        s.position_map.append(s.words.index(w) + 1)
                    else:
                        s.words.append(w)
                        s.lex_ids.append(lex_id)
                        s.position_map.append(len(s.words))
                # Sense keys name a satellite's head by its first word as written, marker and all:
                # "above%5:00:00:preceding(a):00".
                s.raw_first, s.raw_first_lexid = fields[4].lower(), s.lex_ids[0]
                i = 4 + 2 * n
                count = int(fields[i])
                i += 1
                s.ptrs = []
                for _ in range(count):
                    sym, toff, tpos, st = fields[i:i + 4]
                    i += 4
                    if sym in KIND:
                        s.ptrs.append((KIND[sym], (SS_TYPE_POS[tpos], int(toff)), int(st[:2], 16),
                                       int(st[2:], 16)))
                by_key[s.key] = s
                synsets.append(s)
    index = {}  # (lemma, pos) -> [synset key in sense order]
    for p, name in enumerate(POS_FILES):
        with open(os.path.join(wn, "index." + name), encoding="ascii") as f:
            for line in f:
                if line.startswith("  "):
                    continue
                fields = line.split()
                lemma, synset_cnt, p_cnt = fields[0], int(fields[2]), int(fields[3])
                offs = fields[6 + p_cnt:]  # after the pointer symbols, sense_cnt and tagsense_cnt
                assert len(offs) == synset_cnt, line
                index[(lemma, p)] = [(p, int(o)) for o in offs]
    tags = {}
    with open(os.path.join(wn, "cntlist.rev"), encoding="ascii") as f:
        for line in f:
            key, _sense, count = line.split()
            tags[key] = int(count)
    exceptions = {}  # (form, pos) -> [base]
    for p, name in enumerate(POS_FILES):
        with open(os.path.join(wn, name + ".exc"), encoding="ascii") as f:
            for line in f:
                fields = line.split()
                if len(fields) >= 2:
                    exceptions.setdefault((fields[0], p), [])
                    for b in fields[1:]:
                        if b not in exceptions[(fields[0], p)]:
                            exceptions[(fields[0], p)].append(b)
    with open(os.path.join(wn, "data.verb"), encoding="ascii") as f:
        license_lines = []
        for line in f:
            if not line.startswith("  "):
                break
            license_lines.append(re.sub(r"^\s+\d+ ?", "", line).rstrip())
    license_text = "\n".join(license_lines).strip()

    # Sense numbers and tag counts of each (synset, word).
    for s in synsets:
        s.senses, s.tags = [], []
        head = ""
        if s.satellite:
            heads = [t for k, t, _, _ in s.ptrs if k == KIND["&"] and not by_key[t].satellite]
            h = by_key[heads[0]]
            head = "%s:%02d" % (h.raw_first, h.raw_first_lexid)
        for w, lex_id in zip(s.words, s.lex_ids):
            s.senses.append(index[(w, s.pos)].index(s.key) + 1)
            ss_type = 5 if s.satellite else s.pos + 1
            key = "%s%%%d:%02d:%02d:%s" % (w, ss_type, s.lexfile, lex_id, head or ":")
            s.tags.append(min(tags.get(key, 0), 65535))
    return synsets, by_key, index, exceptions, license_text


def select(synsets, by_key, only):
    """The synsets of the given words (any part of speech), their pertainyms and antonyms, and the
    hypernym closure of all of those."""
    words = set(w.strip().lower().replace(" ", "_") for w in only.split(",") if w.strip())
    keep = set(s.key for s in synsets if words & set(s.words))
    for k in list(keep):
        keep.update(t for kind, t, _, _ in by_key[k].ptrs if kind in (KIND["\\"], KIND["!"]))
    todo = list(keep)
    while todo:
        s = by_key[todo.pop()]
        for kind, t, _, _ in s.ptrs:
            if kind in HYPERNYM_KINDS and t not in keep:
                keep.add(t)
                todo.append(t)
    return [s for s in synsets if s.key in keep]


class Encoded:
    """The payload's pieces and where (relative to each section's data) interesting fields start."""


def word_entry(shared, suffix):
    """One front-coded string: a byte shared * 16 + suffix length when shared < 15 and the suffix is
    shorter than 16 (97% of WordNet's), else 0xFF, varint shared, varint suffix length; the suffix."""
    if shared < 15 and len(suffix) < 16:
        return bytes([shared * 16 + len(suffix)]) + suffix
    return b"\xff" + varint(shared) + varint(len(suffix)) + suffix


LEXNAMES = ("adj.all adj.pert adv.all noun.Tops noun.act noun.animal noun.artifact noun.attribute noun.body "
            "noun.cognition noun.communication noun.event noun.feeling noun.food noun.group noun.location "
            "noun.motive noun.object noun.person noun.phenomenon noun.plant noun.possession noun.process "
            "noun.quantity noun.relation noun.shape noun.state noun.substance noun.time verb.body verb.change "
            "verb.cognition verb.communication verb.competition verb.consumption verb.contact verb.creation "
            "verb.emotion verb.motion verb.perception verb.possession verb.social verb.stative verb.weather "
            "adj.ppl").split()

SYMMETRIC_KINDS = (4, 7, 8, 11)  # similar to, antonym, derivation, verb group: one direction is stored


def encode(synsets, by_key, exceptions, info):
    chosen = set(s.key for s in synsets)
    for i, s in enumerate(synsets):
        s.id = i
    # Sense numbers: ranks among the chosen synsets (the same as WordNet's when all are chosen).
    senses = {}
    for s in synsets:
        for w, n in zip(s.words, s.senses):
            senses.setdefault((w, s.pos), []).append((n, s.id))
    rank, implicit = {}, set()
    for (w, p), lst in senses.items():
        ordered = sorted(lst)
        for r, (_, sid) in enumerate(ordered):
            rank[(w, p, sid)] = r + 1
        if [sid for _, sid in ordered] == sorted(sid for _, sid in lst):
            implicit.add((w, p))  # sense order is synset order: the numbers need not be stored
    lemma_pos = set(senses)

    exc = {}
    for (form, p), bases in exceptions.items():
        kept = [b for b in bases if (b, p) in lemma_pos]
        if kept:
            exc[(form, p)] = kept

    strings = set(w for s in synsets for w in s.words)
    strings.update(form for form, _ in exc)
    for x in strings:
        assert all(0x21 <= ord(c) <= 0x7E for c in x) and len(x) <= 255, x
    words = sorted(strings, key=lambda x: x.encode("ascii"))
    word_id = {w: i for i, w in enumerate(words)}

    # Links: (kind, target id, source word, target word), word positions 1-based, 0 for semantic.
    links = []
    for s in synsets:
        mine = []
        for kind, t, src, dst in s.ptrs:
            if t not in chosen:
                continue
            target = by_key[t]
            if src or dst:
                mine.append((kind, target.id, s.position_map[src - 1], target.position_map[dst - 1]))
            else:
                mine.append((kind, target.id, 0, 0))
        links.append(mine)
    present = set((s.id,) + l for s in synsets for l in links[s.id])
    for s in synsets:
        kept = []
        for l in links[s.id]:
            kind, t, src, dst = l
            if kind in SYMMETRIC_KINDS and (t, kind, s.id, dst, src) in present and (s.id, src) > (t, dst):
                continue  # the reverse is stored; the reader adds this one back
            if kind in SYMMETRIC_KINDS and (s.id, src) == (t, dst):
                continue  # a link to itself says nothing
            kept.append(l)
        links[s.id] = kept
    assert all(len(s.words) <= 32 for s in synsets)

    e = Encoded()
    e.word_count, e.synset_count = len(words), len(synsets)
    e.exception_count = len(exc)
    e.sense_count = sum(len(s.words) for s in synsets)
    e.link_count = sum(len(l) for l in links)

    # WORD
    out = bytearray(varint(len(words)) + varint(sum(len(w) for w in words)))
    e.word_entry_at = []
    prev = b""
    for w in words:
        b = w.encode("ascii")
        shared = 0
        while shared < min(len(prev), len(b)) and prev[shared] == b[shared]:
            shared += 1
        e.word_entry_at.append(len(out))
        out += word_entry(shared, b[shared:])
        prev = b
    e.word = bytes(out)

    # SYNS: runs of one lexicographer file.
    out = bytearray(varint(len(synsets)))
    e.synset_at, e.word_at, e.link_at, e.run_at = [], {}, {}, []
    i = 0
    while i < len(synsets):
        j = i
        while j < len(synsets) and synsets[j].lexfile == synsets[i].lexfile:
            j += 1
        e.run_at.append(len(out))
        out.append(synsets[i].lexfile)
        out += varint(j - i)
        for s in synsets[i:j]:
            e.synset_at.append(len(out))
            out += varint((len(s.words) - 1) | (32 if s.satellite else 0) | (len(links[s.id]) << 6))
            for k, (w, tag) in enumerate(zip(s.words, s.tags)):
                e.word_at[(s.id, k)] = len(out)
                explicit = (w, s.pos) not in implicit
                out += varint(word_id[w] << 2 | (2 if tag else 0) | (1 if explicit else 0))
                if explicit:
                    out += varint(rank[(w, s.pos, s.id)])
                if tag:
                    out += varint(tag)
            for k, (kind, tid, src, dst) in enumerate(links[s.id]):
                e.link_at[(s.id, k)] = len(out)
                out.append(kind | (0x80 if src else 0))
                out += varint(zigzag(tid - s.id))
                if src:
                    out += varint((src - 1) * 32 + (dst - 1))
        i = j
    e.syns = bytes(out)
    e.implicit = implicit
    e.links = links

    # EXCP
    out = bytearray(varint(len(exc)))
    prev = 0
    e.exception_at = []
    for form, p in sorted(exc, key=lambda k: (word_id[k[0]], k[1])):
        wid = word_id[form]
        e.exception_at.append(len(out))
        out += varint(wid - prev) + bytes([p]) + varint(len(exc[(form, p)]))
        for b in exc[(form, p)]:
            out += varint(word_id[b])
        prev = wid
    e.excp = bytes(out)
    e.info = info.encode("utf-8")
    e.words, e.word_id, e.synsets = words, word_id, synsets
    return e


def encode_definitions(synsets):
    """The DEFS section: the verb synsets' definitions (ids as encode() numbers the synsets)."""
    out = bytearray()
    entries = [(i, s.definition) for i, s in enumerate(synsets) if s.pos == 1 and s.definition]
    out += varint(len(entries))
    prev = 0
    for i, d in entries:
        text = d.encode("ascii", "replace")
        assert all(0x20 <= c <= 0x7E for c in text), d
        out += varint(i - prev) + varint(len(text)) + text
        prev = i
    return bytes(out)


def section(tag, data):
    return tag + struct.pack("<I", len(data)) + data


def assemble(e, order=("INFO", "WORD", "SYNS", "EXCP"), replace=None):
    """The file's bytes; `replace` swaps a section's data. Returns (bytes, {tag: data offset})."""
    parts = {"INFO": e.info, "WORD": e.word, "SYNS": e.syns, "EXCP": e.excp}
    parts.update(replace or {})
    payload = bytearray()
    at = {}
    for tag in order:
        at[tag] = HEADER_SIZE + len(payload) + 8
        payload += section(tag.encode("ascii"), parts[tag])
    return header(payload) + bytes(payload), at


def header(payload, crc=None, size=None, version=VERSION):
    crc = zlib.crc32(payload) if crc is None else crc
    size = len(payload) if size is None else size
    return MAGIC + struct.pack("<IIQII", version, 0, size, crc, 0)


def make_info(license_text, command):
    return ("story2motion lexicon, derived from WordNet 3.0 (Princeton University, "
            "https://wordnet.princeton.edu/).\n"
            "Made by: " + command + "\n\n" + license_text + "\n")


def varint_len(buf, at):
    n = 1
    while buf[at + n - 1] & 0x80:
        n += 1
    return n


def write_fixtures(dirname, synsets, by_key, exceptions, license_text, command):
    """The tiny lexicon, malformed variants of it and expected-errors.txt."""
    os.makedirs(dirname, exist_ok=True)
    e = encode(synsets, by_key, exceptions, make_info(license_text, command))
    good, at = assemble(e)
    expected = []

    def put(name, data, offset, message):
        with open(os.path.join(dirname, name), "wb") as f:
            f.write(data)
        expected.append("%s %s %s" % (name, "-" if offset is None else offset, message))

    def with_section(tag, data):
        return assemble(e, replace={tag: data})[0]

    def splice(buf, pos, length, new):
        return buf[:pos] + new + buf[pos + length:]

    def replace_varint(buf, pos, value):
        return splice(buf, pos, varint_len(buf, pos), varint(value))

    put("tiny.s2mlex", good, None, "ok")
    # With the optional DEFS section (verb definitions), and two defects in it.
    defs = encode_definitions(synsets)
    with_defs = ("INFO", "WORD", "SYNS", "EXCP", "DEFS")
    good_defs, dat = assemble(e, order=with_defs, replace={"DEFS": defs})
    put("with-definitions.s2mlex", good_defs, None, "ok")
    first = varint_len(defs, 0)
    put("defs-range.s2mlex", assemble(e, order=with_defs, replace={"DEFS": replace_varint(defs, first, e.synset_count + 5)})[0],
        dat["DEFS"] + first, "definition of synset %d out of range (%d synsets)" % (e.synset_count + 5, e.synset_count))
    put("defs-trailing.s2mlex", assemble(e, order=with_defs, replace={"DEFS": defs + b"\0"})[0],
        dat["DEFS"] + len(defs), "data after the last definition")
    put("empty.s2mlex", b"", 0, "empty file")
    put("text.s2mlex", b"walk v 1\nrun v 2\n", 0, "not a story2motion lexicon")
    put("truncated-header.s2mlex", good[:20], 20, "truncated header (20 of 32 bytes)")
    half = len(good) // 2
    put("truncated.s2mlex", good[:half], half,
        "truncated: the header promises %d payload bytes, the file has %d" % (len(good) - 32, half - 32))
    put("bad-version.s2mlex", splice(good, 8, 4, struct.pack("<I", 7)), 8, "unsupported lexicon version 7")
    flipped = bytearray(good)
    flipped[at["SYNS"] + 40] ^= 0x10
    put("bad-checksum.s2mlex", bytes(flipped), 24, "checksum mismatch")
    put("trailing.s2mlex", good + b"\0\0\0\0", len(good), "trailing data after the payload")

    # Defects behind a valid checksum: the sections.
    missing = assemble(e, order=("INFO", "WORD", "EXCP"))[0]
    put("missing-synsets.s2mlex", missing, HEADER_SIZE, "no SYNS section")
    dup, dup_at = assemble(e, order=("INFO", "WORD", "SYNS", "EXCP", "WORD"))
    put("duplicate-section.s2mlex", dup, dup_at["WORD"] - 8, "duplicate WORD section")
    payload = bytearray(good[HEADER_SIZE:])
    size_at = at["EXCP"] - 4 - HEADER_SIZE
    payload[size_at:size_at + 4] = struct.pack("<I", len(e.excp) + 100)
    put("section-past-end.s2mlex", header(bytes(payload)) + bytes(payload), at["EXCP"] - 4,
        "section 'EXCP' runs past the end of the payload")

    # WORD.
    i = next(i for i in range(2, len(e.words))
             if e.word[e.word_entry_at[i]] != 0xFF and len(e.words[i - 1]) + 1 < 15)
    w = bytearray(e.word)
    w[e.word_entry_at[i]] = (len(e.words[i - 1]) + 1) * 16 + (w[e.word_entry_at[i]] & 15)
    put("bad-prefix.s2mlex", with_section("WORD", bytes(w)), at["WORD"] + e.word_entry_at[i],
        "shared prefix of %d bytes but the previous word has %d" % (len(e.words[i - 1]) + 1, len(e.words[i - 1])))
    words = list(e.words)
    words[3], words[4] = words[4], words[3]
    out, prev, entry_at = bytearray(e.word[:varint_len(e.word, 0)] + varint(sum(map(len, words)))), b"", []
    for x in words:
        b = x.encode("ascii")
        shared = 0
        while shared < min(len(prev), len(b)) and prev[shared] == b[shared]:
            shared += 1
        entry_at.append(len(out))
        out += word_entry(shared, b[shared:])
        prev = b
    put("unsorted-words.s2mlex", with_section("WORD", bytes(out)), at["WORD"] + entry_at[4],
        "'%s' is not sorted after '%s'" % (words[4], words[3]))
    put("word-count.s2mlex", with_section("WORD", replace_varint(e.word, 0, 10 ** 6)), at["WORD"],
        "word count 1000000 does not fit")
    put("bad-varint.s2mlex", with_section("WORD", b"\xff\xff\xff\xff\xff\xff\x01"), at["WORD"],
        "bad number")
    put("word-short.s2mlex", with_section("WORD", e.word[:-2]), at["WORD"] + len(e.word) - 2,
        "the WORD section ends inside a record")

    # SYNS.
    run0 = e.run_at[0]
    put("bad-lexfile.s2mlex", with_section("SYNS", splice(e.syns, run0, 1, b"\x2d")), at["SYNS"] + run0,
        "bad lexicographer file 45")
    # The first run (nouns) relabelled as verbs: the second run's nouns then come after verbs.
    second = e.synsets[next(i for i, at in enumerate(e.synset_at) if at > e.run_at[1])]
    assert e.synsets[0].pos == 0 and second.pos == 0
    put("pos-order.s2mlex", with_section("SYNS", splice(e.syns, run0, 1, b"\x1d")), at["SYNS"] + e.run_at[1],
        "%s synsets after verb synsets" % LEXNAMES[second.lexfile])
    noun = next(s for s in e.synsets if s.pos == 0)
    p = e.synset_at[noun.id]
    h = e.syns[p] | 0  # low byte of the header varint holds the word count and the satellite flag
    put("bad-satellite.s2mlex", with_section("SYNS", splice(e.syns, p, 1, bytes([h | 32]))), at["SYNS"] + p,
        "satellite flag on a noun synset")
    p = e.word_at[(0, 0)]
    old = e.syns[p]
    flags = old & 3
    put("bad-word-id.s2mlex", with_section("SYNS", replace_varint(e.syns, p, (e.word_count + 5) << 2 | flags)),
        at["SYNS"] + p, "word id %d out of range (%d words)" % (e.word_count + 5, e.word_count))
    (sid, _), lat = min(e.link_at.items(), key=lambda kv: kv[1])
    put("bad-link-target.s2mlex", with_section("SYNS", replace_varint(e.syns, lat + 1, zigzag(e.synset_count + 10 - sid))),
        at["SYNS"] + lat + 1, "link target %d out of range (%d synsets)" % (e.synset_count + 10, e.synset_count))
    put("bad-link-kind.s2mlex", with_section("SYNS", splice(e.syns, lat, 1, b"\x3f")), at["SYNS"] + lat,
        "unknown link kind 63")
    # A word whose sense numbers are stored (its sense order is not synset order), with two senses in
    # one part of speech: give the second (in file order) the first's number, or one out of range.
    s, k, first = next((s, k, t) for s in e.synsets for k, word in enumerate(s.words)
                       if (word, s.pos) not in e.implicit
                       for t in e.synsets[:s.id] if t.pos == s.pos and word in t.words)
    word = s.words[k]
    p = e.word_at[(s.id, k)]
    sense_at = p + varint_len(e.syns, p)
    q = e.word_at[(first.id, first.words.index(word))]
    first_sense = e.syns[q + varint_len(e.syns, q)]
    assert e.syns[sense_at] != first_sense and first_sense < 0x80
    pos_name = ["noun", "verb", "adjective", "adverb"][s.pos]
    put("duplicate-sense.s2mlex", with_section("SYNS", replace_varint(e.syns, sense_at, first_sense)),
        at["SYNS"] + sense_at, "sense %d of '%s' (%s) given twice" % (first_sense, word, pos_name))
    count = sum(1 for t in e.synsets if t.pos == s.pos and word in t.words)
    put("sense-range.s2mlex", with_section("SYNS", replace_varint(e.syns, sense_at, 99)),
        at["SYNS"] + sense_at, "sense 99 of '%s' (%s), which has %d" % (word, pos_name, count))
    put("syns-trailing.s2mlex", with_section("SYNS", e.syns + b"\0"), at["SYNS"] + len(e.syns),
        "data after the last synset")
    put("syns-short.s2mlex", with_section("SYNS", e.syns[:-3]), at["SYNS"] + len(e.syns) - 3,
        "the SYNS section ends inside a record")

    # EXCP: the first entry's first base out of range.
    p = e.exception_at[0]
    p += varint_len(e.excp, p) + 1
    p += varint_len(e.excp, p)
    put("bad-exception.s2mlex", with_section("EXCP", replace_varint(e.excp, p, e.word_count)),
        at["EXCP"] + p, "word id %d out of range (%d words)" % (e.word_count, e.word_count))

    with open(os.path.join(dirname, "expected-errors.txt"), "w", encoding="ascii") as f:
        f.write("# Written by scripts/gen-lexicon.py --fixtures: FILE OFFSET MESSAGE. The reader must fail\n"
                "# with where() = FILE@OFFSET and a message() that starts with MESSAGE; '-' means FILE loads.\n")
        f.write("\n".join(expected) + "\n")
    print("%s: %d files, tiny.s2mlex %d bytes (%d words, %d synsets)"
          % (dirname, len(expected), len(good), e.word_count, e.synset_count), file=sys.stderr)


TEST_WORDS = "walk,stroll,jog,run,slowly,happily,tired,child,bench,glass,big"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("wordnet", nargs="?", default="/usr/share/wordnet")
    ap.add_argument("--out", default=None, help="default: data/lexicon.s2mlex beside this script's folder")
    ap.add_argument("--only", default=None, help="comma-separated words: a tiny lexicon")
    ap.add_argument("--fixtures", default=None, help="write the test fixtures into this folder instead")
    a = ap.parse_args()

    synsets, by_key, _index, exceptions, license_text = read_wordnet(a.wordnet)
    if a.fixtures:
        command = "scripts/gen-lexicon.py %s --fixtures %s" % (a.wordnet, a.fixtures)
        chosen = select(synsets, by_key, TEST_WORDS)
        write_fixtures(a.fixtures, chosen, by_key, exceptions, license_text, command)
        return
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "lexicon.s2mlex")
    command = "scripts/gen-lexicon.py " + a.wordnet + (" --only " + a.only if a.only else "")
    if a.only:
        synsets = select(synsets, by_key, a.only)
    e = encode(synsets, by_key, exceptions, make_info(license_text, command))
    defs = encode_definitions(synsets)
    data, _ = assemble(e, order=("INFO", "WORD", "SYNS", "EXCP", "DEFS"), replace={"DEFS": defs})
    tmp = out + ".partial"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, out)
    print("%s: %d bytes; %d words (lemmas and exception forms), %d synsets, %d word senses, %d links, "
          "%d exceptions; sections WORD %d, SYNS %d, EXCP %d, DEFS %d, INFO %d bytes"
          % (os.path.relpath(out), len(data), e.word_count, e.synset_count, e.sense_count, e.link_count,
             e.exception_count, len(e.word), len(e.syns), len(e.excp), len(defs), len(e.info)), file=sys.stderr)


if __name__ == "__main__":
    main()
