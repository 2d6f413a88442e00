#!/usr/bin/env python3
"""LTLf formula (ltldiff syntax, as printed by `ltldiff parse --full-parens`) to MONA's M2L-Str
first-order encoding, the standard one (each temporal operator a quantified position; see
docs/performance.md, "Automata"). Reads one formula per line on standard input, or the formula
given as the argument; writes the MONA program to standard output."""
import re
import sys

TOKEN = re.compile(r"\s*(<->|->|WX|[()!&|XFGURW]|true|false|[a-z_][A-Za-z0-9_]*)")
UNARY = {"!", "X", "WX", "F", "G"}
BINARY = {"&", "|", "->", "<->", "U", "R", "W"}


def tokenize(text):
    pos, out = 0, []
    text = text.strip()
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m:
            raise SystemExit(f"ltlf2mona: cannot read {text[pos:pos + 20]!r}")
        out.append(m.group(1))
        pos = m.end()
    return out


class Parser:
    """Fully parenthesised input: every compound operand of an operator is in parentheses."""

    def __init__(self, tokens):
        self.t, self.i = tokens, 0

    def peek(self):
        return self.t[self.i] if self.i < len(self.t) else None

    def take(self):
        tok = self.peek()
        self.i += 1
        return tok

    def expr(self):
        left = self.primary()
        while self.peek() in BINARY:
            op = self.take()
            left = (op, left, self.primary())
        return left

    def primary(self):
        tok = self.take()
        if tok == "(":
            e = self.expr()
            if self.take() != ")":
                raise SystemExit("ltlf2mona: expected ')'")
            return e
        if tok in UNARY:
            return (tok, self.primary())
        if tok in ("true", "false"):
            return (tok,)
        if tok is None or not re.match(r"[a-z_]", tok):
            raise SystemExit(f"ltlf2mona: unexpected {tok!r}")
        return ("atom", tok)


def atoms(e, out):
    if e[0] == "atom":
        out.add(e[1])
    for c in e[1:]:
        if isinstance(c, tuple):
            atoms(c, out)
    return out


def var(name):
    return "P_" + name


class Encoder:
    def __init__(self):
        self.fresh = 0

    def pos(self):
        self.fresh += 1
        return f"x{self.fresh}"

    def fo(self, e, t):
        k = e[0]
        if k == "atom":
            return f"({t} in {var(e[1])})"
        if k in ("true", "false"):
            return f"({k})"
        if k == "!":
            return f"~{self.fo(e[1], t)}"
        if k in ("&", "|", "->", "<->"):
            mona = {"&": "&", "|": "|", "->": "=>", "<->": "<=>"}[k]
            return f"({self.fo(e[1], t)} {mona} {self.fo(e[2], t)})"
        y = self.pos()
        if k == "X":
            return f"(ex1 {y}: ({y} = {t} + 1 & {self.fo(e[1], y)}))"
        if k == "WX":
            return f"(({t} = max $) | (ex1 {y}: ({y} = {t} + 1 & {self.fo(e[1], y)})))"
        if k == "F":
            return f"(ex1 {y}: ({t} <= {y} & {self.fo(e[1], y)}))"
        if k == "G":
            return f"(all1 {y}: ({t} <= {y} => {self.fo(e[1], y)}))"
        z = self.pos()
        if k == "U":
            return (f"(ex1 {y}: ({t} <= {y} & {self.fo(e[2], y)} & "
                    f"(all1 {z}: ({t} <= {z} & {z} < {y}) => {self.fo(e[1], z)})))")
        if k == "R":  # b holds up to and including the first a, or to the end
            w = self.pos()
            return (f"((ex1 {y}: ({t} <= {y} & {self.fo(e[1], y)} & "
                    f"(all1 {z}: ({t} <= {z} & {z} <= {y}) => {self.fo(e[2], z)}))) | "
                    f"(all1 {w}: ({t} <= {w} => {self.fo(e[2], w)})))")
        if k == "W":  # a U b | G a
            w = self.pos()
            return (f"((ex1 {y}: ({t} <= {y} & {self.fo(e[2], y)} & "
                    f"(all1 {z}: ({t} <= {z} & {z} < {y}) => {self.fo(e[1], z)}))) | "
                    f"(all1 {w}: ({t} <= {w} => {self.fo(e[1], w)})))")
        raise SystemExit(f"ltlf2mona: unknown operator {k}")


def translate(text):
    p = Parser(tokenize(text))
    e = p.expr()
    if p.peek() is not None:
        raise SystemExit(f"ltlf2mona: trailing input at {p.peek()!r}")
    names = sorted(atoms(e, set()))
    head = "m2l-str;\n"
    if names:
        head += "var2 " + ", ".join(var(n) for n in names) + ";\n"
    return head + Encoder().fo(e, "0") + ";\n"


if __name__ == "__main__":
    text = sys.argv[1] if len(sys.argv) > 1 else sys.stdin.read()
    sys.stdout.write(translate(text))
