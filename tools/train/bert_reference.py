#!/usr/bin/python3
"""The PyTorch reference of s2m::bert_encoder (include/s2m/text/bert_encoder.hpp): a tiny BERT with
random weights and HuggingFace's names and semantics, written by hand with torch ops (the
`transformers` package is not needed), and HuggingFace's uncased BertTokenizer (BasicTokenizer then
WordpieceTokenizer), also by hand. It writes the parity fixture of tests/text/test_bert_encoder.cpp:

  tests/fixtures/text/bert_tiny.safetensors   the weights (F32; vocabulary tests/fixtures/text/vocab_tiny.txt,
                                              hidden 32, 2 layers, 4 heads, intermediate 48, 32 positions)
  tests/fixtures/text/bert_tiny_cases.json    sentences with their token ids and pooled embeddings, and one
                                              sentence's last hidden states

  /usr/bin/python3 tools/train/bert_reference.py tests/fixtures/text

The sentence embedding is sentence-transformers' (all-MiniLM-L6-v2): the mean of the last hidden
states over every token ([CLS] and [SEP] included), L2-normalised; all zeros when the text has no
word piece but [UNK] (s2m::text_encoder's "no word the encoder knows").
"""
import json
import math
import os
import sys
import unicodedata

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import model  # noqa: E402  (write_safetensors)

HIDDEN, LAYERS, HEADS, INTERMEDIATE, POSITIONS, TYPES = 32, 2, 4, 48, 32, 2
EPS = 1e-12


# --- HuggingFace's BertTokenizer (tokenization_bert.py), uncased -------------------------------

def is_whitespace(ch):
    return ch in " \t\n\r" or unicodedata.category(ch) == "Zs"


def is_control(ch):
    if ch in "\t\n\r":
        return False
    return unicodedata.category(ch).startswith("C")


def is_punctuation(ch):
    cp = ord(ch)
    if 33 <= cp <= 47 or 58 <= cp <= 64 or 91 <= cp <= 96 or 123 <= cp <= 126:
        return True
    return unicodedata.category(ch).startswith("P")


def is_chinese(cp):
    return (0x4E00 <= cp <= 0x9FFF or 0x3400 <= cp <= 0x4DBF or 0x20000 <= cp <= 0x2A6DF or
            0x2A700 <= cp <= 0x2B73F or 0x2B740 <= cp <= 0x2B81F or 0x2B820 <= cp <= 0x2CEAF or
            0xF900 <= cp <= 0xFAFF or 0x2F800 <= cp <= 0x2FA1F)


def strip_accents(text):
    return "".join(c for c in unicodedata.normalize("NFD", text) if unicodedata.category(c) != "Mn")


def split_on_punctuation(text):
    out, start_new = [], True
    for ch in text:
        if is_punctuation(ch):
            out.append([ch])
            start_new = True
        else:
            if start_new:
                out.append([])
            start_new = False
            out[-1].append(ch)
    return ["".join(x) for x in out]


def basic_tokenize(text):
    cleaned = []
    for ch in text:
        cp = ord(ch)
        if cp == 0 or cp == 0xFFFD or is_control(ch):
            continue
        cleaned.append(" " if is_whitespace(ch) else ch)
    text = "".join(cleaned)
    text = "".join(f" {ch} " if is_chinese(ord(ch)) else ch for ch in text)
    text = unicodedata.normalize("NFC", text)
    words = []
    for token in text.strip().split():
        words.extend(split_on_punctuation(strip_accents(token.lower())))
    return " ".join(words).strip().split()


def wordpiece(word, vocab, max_chars=100):
    if len(word) > max_chars:
        return ["[UNK]"]
    pieces, start = [], 0
    while start < len(word):
        end, found = len(word), None
        while start < end:
            sub = word[start:end]
            if start > 0:
                sub = "##" + sub
            if sub in vocab:
                found = sub
                break
            end -= 1
        if found is None:
            return ["[UNK]"]
        pieces.append(found)
        start = end
    return pieces


def encode(text, vocab, max_length=POSITIONS):
    pieces = [p for w in basic_tokenize(text) for p in wordpiece(w, vocab)]
    pieces = pieces[: max_length - 2]
    return [vocab["[CLS]"]] + [vocab[p] for p in pieces] + [vocab["[SEP]"]]


# --- BertModel's forward pass (modeling_bert.py), eval mode ------------------------------------

def layer_norm(x, gain, bias):
    return torch.nn.functional.layer_norm(x, (x.shape[-1],), gain, bias, EPS)


def bert_forward(w, ids):
    t = len(ids)
    x = (w["embeddings.word_embeddings.weight"][torch.tensor(ids)] + w["embeddings.position_embeddings.weight"][:t] +
         w["embeddings.token_type_embeddings.weight"][0])
    x = layer_norm(x, w["embeddings.LayerNorm.weight"], w["embeddings.LayerNorm.bias"])
    dh = HIDDEN // HEADS
    for i in range(LAYERS):
        p = f"encoder.layer.{i}."

        def linear(name, v):
            return v @ w[p + name + ".weight"].T + w[p + name + ".bias"]

        q, k, v = (linear("attention.self." + n, x).view(t, HEADS, dh).transpose(0, 1) for n in ("query", "key", "value"))
        scores = q @ k.transpose(-1, -2) / math.sqrt(dh)
        ctx = (torch.softmax(scores, dim=-1) @ v).transpose(0, 1).reshape(t, HIDDEN)
        a = layer_norm(linear("attention.output.dense", ctx) + x, w[p + "attention.output.LayerNorm.weight"],
                       w[p + "attention.output.LayerNorm.bias"])
        h = torch.nn.functional.gelu(linear("intermediate.dense", a))  # the exact erf form, HF's "gelu"
        x = layer_norm(linear("output.dense", h) + a, w[p + "output.LayerNorm.weight"], w[p + "output.LayerNorm.bias"])
    return x


def sentence_embedding(w, ids, vocab):
    unk, cls, sep = vocab["[UNK]"], vocab["[CLS]"], vocab["[SEP]"]
    if all(i in (unk, cls, sep) for i in ids):
        return torch.zeros(HIDDEN)
    pooled = bert_forward(w, ids).mean(dim=0)
    return pooled / pooled.norm()


def random_weights(vocab_size, gen):
    def randn(*shape, std=1.0):
        return torch.randn(shape, generator=gen) * std

    w = {
        "embeddings.word_embeddings.weight": randn(vocab_size, HIDDEN, std=0.5),
        "embeddings.position_embeddings.weight": randn(POSITIONS, HIDDEN, std=0.3),
        "embeddings.token_type_embeddings.weight": randn(TYPES, HIDDEN, std=0.3),
        "embeddings.LayerNorm.weight": 1 + randn(HIDDEN, std=0.2),
        "embeddings.LayerNorm.bias": randn(HIDDEN, std=0.1),
    }
    for i in range(LAYERS):
        p = f"encoder.layer.{i}."
        for name, out, inp in [("attention.self.query", HIDDEN, HIDDEN), ("attention.self.key", HIDDEN, HIDDEN),
                               ("attention.self.value", HIDDEN, HIDDEN), ("attention.output.dense", HIDDEN, HIDDEN),
                               ("intermediate.dense", INTERMEDIATE, HIDDEN), ("output.dense", HIDDEN, INTERMEDIATE)]:
            scale = 2.0 if name in ("attention.self.query", "attention.self.key") else 1.0  # attention far from uniform
            w[p + name + ".weight"] = randn(out, inp, std=scale / math.sqrt(inp))
            w[p + name + ".bias"] = randn(out, std=0.1)
        for name in ("attention.output.LayerNorm", "output.LayerNorm"):
            w[p + name + ".weight"] = 1 + randn(HIDDEN, std=0.2)
            w[p + name + ".bias"] = randn(HIDDEN, std=0.1)
    return w


SENTENCES = [
    "A man walks slowly.",
    "The woman is running, then jumps!",
    "Café naïve RÉSUMÉ",
    "走跑人 and 한",
    "Unbelievable!!!",
    "Καλή ёж — «cheerful»",
    "he\tturns left\u00a0and then right,\nwalks forward and back while waving his arms over the bench in the park, "
    "then sits down on the bench and waves happily to the old man.",  # over 32 tokens: truncated
    "sit\u0007 down\u200b on (a) bench: 10 21",
    "xyzzy qwerty",
    "",
]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "tests/fixtures/text"
    with open(os.path.join(out, "vocab_tiny.txt"), encoding="utf-8") as f:
        vocab = {line.rstrip("\n"): i for i, line in enumerate(f)}
    gen = torch.Generator().manual_seed(2024)
    w = random_weights(len(vocab), gen)
    model.write_safetensors(os.path.join(out, "bert_tiny.safetensors"), w,
                            {"num_attention_heads": HEADS, "hidden_act": "gelu"})

    def floats(t):
        return [float(f"{x:.8g}") for x in t.reshape(-1).tolist()]

    cases = []
    with torch.no_grad():
        for text in SENTENCES:
            ids = encode(text, vocab)
            cases.append({"text": text, "ids": ids, "embedding": floats(sentence_embedding(w, ids, vocab))})
        first = encode(SENTENCES[0], vocab)
        hidden = floats(bert_forward(w, first))
    doc = {"weights": "bert_tiny.safetensors", "vocab": "vocab_tiny.txt", "max_tokens": POSITIONS,
           "cases": cases, "hidden_of_first": hidden}
    with open(os.path.join(out, "bert_tiny_cases.json"), "w", encoding="utf-8") as f:  # one case a line
        def dump(v):
            return json.dumps(v, ensure_ascii=False, separators=(",", ":"))
        f.write("{\n")
        for key in ("weights", "vocab", "max_tokens"):
            f.write(f" {dump(key)}:{dump(doc[key])},\n")
        f.write(' "cases":[\n  ' + ",\n  ".join(dump(c) for c in cases) + "],\n")
        f.write(f' "hidden_of_first":{dump(hidden)}\n}}\n')
    json.load(open(os.path.join(out, "bert_tiny_cases.json"), encoding="utf-8"))
    for c in cases:
        print(len(c["ids"]), c["ids"], repr(c["text"]))


if __name__ == "__main__":
    main()
