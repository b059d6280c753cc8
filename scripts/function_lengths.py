#!/usr/bin/env python3
"""Lists the C++ function bodies longer than N lines (default 150).

    scripts/function_lengths.py [--max-lines N] [--list] [PATH...]

PATH: files or folders (default: common/ sph/ fem/ coupling/ apps/ of the repository this
script is in); every .h/.hh/.hpp/.cc/.cpp/.cxx file below them is read.  A function body's
length is the number of lines from the line of its opening brace to the line of its closing
brace, both included.  Prints one line per body over the bound, "path:line: name: N lines",
longest first, and exits with 1 if there is any (2 if a file cannot be parsed), 0 otherwise.
--list prints every body with its length instead (longest first) and exits with 0.

The parse is a brace matcher, not a compiler: comments, string and character literals (raw
strings and digit separators included) and preprocessor lines are blanked first; then a brace
at namespace or class scope opens a function body when the declaration before it has a
parameter list, and an initializer otherwise (`= {...}`, `x{...}`; a lambda assigned at
namespace or class scope, `f = [](...) {...}`, counts as a function).  Braces inside a body
(blocks, lambdas, local classes, initializers) belong to that body.  Constructor initializer
lists with braces (`: a_{x}, b_(y) {`) are handled.  Python 3, standard library only.
"""

import argparse
import bisect
import os
import re
import sys

EXTENSIONS = (".h", ".hh", ".hpp", ".cc", ".cpp", ".cxx")
DEFAULT_ROOTS = ("common", "sph", "fem", "coupling", "apps")
# Words that may stand before a parenthesis in a declaration without naming a function.
NOT_A_NAME = {"decltype", "alignas", "alignof", "sizeof", "noexcept", "__attribute__",
              "__declspec", "static_assert", "requires", "throw"}
SCOPE_KEYWORDS = ("namespace", "extern")
CLASS_KEYWORDS = ("class", "struct", "union")


class ParseError(Exception):
    pass


def blank(text, start, end):
    """`text[start:end]` with every character but the newlines replaced by a space."""
    return re.sub(r"[^\n]", " ", text[start:end])


def end_of_quoted(text, i):
    """The offset after the string or character literal that opens at `text[i]` (its quote)."""
    j = i + 1
    while j < len(text) and text[j] != text[i]:
        if text[j] == "\\":
            j += 1
        elif text[j] == "\n":
            raise ParseError("unterminated literal at offset %d" % i)
        j += 1
    return j + 1


def strip_code(text):
    """The text with comments, literals and preprocessor lines blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    line_start = True  # only white space since the last newline
    while i < n:
        c = text[i]
        if c == "\n":
            out.append(c)
            i += 1
            line_start = True
            continue
        if line_start and c == "#":  # preprocessor line, with its continuations
            j = i
            while j < n and text[j] != "\n":
                if text.startswith("/*", j):  # a comment may span lines
                    k = text.find("*/", j + 2)
                    j = n if k < 0 else k + 2
                    continue
                if text[j] == "\\" and j + 1 < n and text[j + 1] == "\n":
                    j += 2
                    continue
                j += 1
            out.append(blank(text, i, j))
            i = j
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(blank(text, i, j))
            i = j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(blank(text, i, j))
            i = j
            continue
        if c == '"':
            prefix = re.search(r"(?:u8|u|U|L)?R$", text[max(0, i - 3):i])
            before = i - len(prefix.group(0)) - 1 if prefix else -1
            if prefix and (before < 0 or not (text[before].isalnum() or text[before] == "_")):
                m = re.match(r'"([^()\\ \t\n]{0,16})\(', text[i:])
                if not m:
                    raise ParseError("bad raw string at offset %d" % i)
                close = ")" + m.group(1) + '"'
                j = text.find(close, i + m.end())
                if j < 0:
                    raise ParseError("unterminated raw string at offset %d" % i)
                j += len(close)
            else:
                j = end_of_quoted(text, i)
            out.append('"' + blank(text, i + 1, j - 1) + '"')
            i = j
            continue
        if c == "'":
            # a digit separator (1'000'000) follows a digit of a number
            k = i - 1
            while k >= 0 and (text[k].isalnum() or text[k] in "_.'"):
                k -= 1
            token = text[k + 1:i]
            if token and token[0].isdigit():
                out.append(" ")
                i += 1
                continue
            j = end_of_quoted(text, i)
            out.append("'" + blank(text, i + 1, j - 1) + "'")
            i = j
            continue
        out.append(c)
        i += 1
    return "".join(out)


def top_level(head):
    """`head` with the contents of its (), [] and <> removed, the brackets kept (a declaration
    at namespace or class scope has no comparison outside parentheses)."""
    out, depth = [], 0
    for i, c in enumerate(head):
        if c == ">" and i > 0 and head[i - 1] == "-":  # a trailing return type's ->
            continue
        if c in "([<":
            if depth == 0:
                out.append(c)
            depth += 1
        elif c in ")]>":
            depth = max(0, depth - 1)
            if depth == 0:
                out.append(c)
        elif depth == 0:
            out.append(c)
    return "".join(out)


def drop_template_prefix(head):
    """`head` without leading `template <...>` clauses and access specifiers."""
    while True:
        head = head.lstrip()
        m = re.match(r"(public|private|protected)\s*:(?!:)", head)
        if m:
            head = head[m.end():]
            continue
        m = re.match(r"template\s*<", head)
        if not m:
            return head
        depth, j = 1, m.end()
        while j < len(head) and depth > 0:
            depth += {"<": 1, ">": -1}.get(head[j], 0)
            j += 1
        head = head[j:]


def function_name(head):
    """The name of the function declared by `head` (the text before its body), or None if
    `head` declares no function (an initializer)."""
    head = re.sub(r"\[\[.*?\]\]", " ", head, flags=re.S)
    operators = []  # operator<, operator() ... become operator_0, operator_1 ... for the search

    def hide(m):
        operators.append("operator" + re.sub(r"\s+", "", m.group(1)))
        return "operator_%d" % (len(operators) - 1)

    head = re.sub(r"\boperator\s*(\(\s*\)|\[\s*\]|[^\s(]+)", hide, head)
    flat = top_level(head)
    eq = [m.start() for m in re.finditer(r"(?<![=!<>+\-*/%&|^])=(?!=)", flat)]
    if eq:
        rhs = flat[eq[-1] + 1:].lstrip()
        if rhs.startswith("["):  # a lambda: named by the variable it initialises
            m = re.search(r"([A-Za-z_]\w*)\s*$", flat[:eq[-1]])
            return (m.group(1) if m else "<lambda>") + " (lambda)"
        return None
    if flat.rstrip().endswith("]"):  # a lambda without parameters
        return None
    for m in re.finditer(r"((?:[A-Za-z_~]\w*\s*(?:<>)?\s*::\s*)*~?[A-Za-z_]\w*)\s*\(", flat):
        name = re.sub(r"\s+", "", m.group(1))
        if name.split("::")[-1] not in NOT_A_NAME:
            return re.sub(r"operator_(\d+)", lambda o: operators[int(o.group(1))], name)
    return None


def in_constructor_initializers(head):
    """Whether `head` has reached a constructor's initializer list: a `:` after the
    parameter list."""
    flat = top_level(head)
    close = flat.find(")")
    return close >= 0 and re.search(r"(?<!:):(?!:)", flat[close:]) is not None


def functions(text):
    """Yields (start offset, end offset, name) of every function body in C++ `text`."""
    code = strip_code(text)
    n = len(code)

    def match(i):  # offset of the brace that closes the one at i
        depth = 0
        for j in range(i, n):
            if code[j] == "{":
                depth += 1
            elif code[j] == "}":
                depth -= 1
                if depth == 0:
                    return j
        raise ParseError("unmatched '{' at offset %d" % i)

    def scope(i, end):  # declarations in code[i:end] at namespace or class scope
        head_start = i
        while i < end:
            c = code[i]
            if c in ";}":
                if c == "}":
                    raise ParseError("unmatched '}' at offset %d" % i)
                head_start = i + 1
            elif c == "(":  # a parameter list may hold braces (default arguments)
                depth = 0
                while i < end:
                    depth += {"(": 1, ")": -1}.get(code[i], 0)
                    if depth == 0:
                        break
                    i += 1
            elif c == "{":
                close = match(i)
                head = code[head_start:i]
                body = drop_template_prefix(head)
                word = re.match(r"\s*([A-Za-z_]\w*)", body)
                word = word.group(1) if word else ""
                before = head.rstrip()[-1:] if head.strip() else ""
                if word in SCOPE_KEYWORDS and "(" not in top_level(body):
                    yield from scope(i + 1, close)
                elif word in CLASS_KEYWORDS:
                    yield from scope(i + 1, close)
                elif word == "enum":
                    pass
                elif (before.isalnum() or before in "_>") and in_constructor_initializers(head):
                    i = close + 1  # a member initialised with braces: the head goes on
                    continue
                else:
                    name = function_name(body)
                    if name is not None:
                        yield i, close, name
                i = close
                head_start = close + 1
            i += 1

    yield from scope(0, n)


def source_files(paths):
    for path in paths:
        if os.path.isfile(path):
            yield path
            continue
        for folder, dirs, files in os.walk(path):
            dirs.sort()
            for f in sorted(files):
                if f.endswith(EXTENSIONS):
                    yield os.path.join(folder, f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="*", help="files or folders (default: %s)" %
                        ", ".join(DEFAULT_ROOTS))
    parser.add_argument("--max-lines", type=int, default=150,
                        help="longest allowed body in lines (default 150)")
    parser.add_argument("--list", action="store_true", help="print every body, longest first")
    args = parser.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    paths = args.paths or [os.path.join(root, d) for d in DEFAULT_ROOTS]
    rows, failed = [], False
    for path in source_files(paths):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        newlines = [m.start() for m in re.finditer("\n", text)]
        shown = os.path.relpath(path, root) if path.startswith(root) else path
        try:
            for start, end, name in functions(text):
                first = bisect.bisect_left(newlines, start) + 1
                last = bisect.bisect_left(newlines, end) + 1
                rows.append((last - first + 1, shown, first, name))
        except ParseError as e:
            print("%s: cannot parse: %s" % (shown, e), file=sys.stderr)
            failed = True
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    long_rows = rows if args.list else [r for r in rows if r[0] > args.max_lines]
    for length, path, line, name in long_rows:
        print("%s:%d: %s: %d lines" % (path, line, name, length))
    if not args.list:
        print("%d of %d function bodies longer than %d lines" %
              (len(long_rows), len(rows), args.max_lines))
    if failed:
        return 2
    return 0 if args.list or not long_rows else 1


if __name__ == "__main__":
    sys.exit(main())
