#!/usr/bin/env python3
"""Lists every C++ function whose body is longer than a limit (CONTRIBUTING.md: 100 lines).

A body's length is counted as clang-tidy's readability-function-size counts it: from the line of
its opening brace to the line of its closing brace. A lambda, or a local class, inside a function
is part of that function; a lambda outside any function counts on its own. Comments, string,
character and raw string literals and preprocessor lines are skipped, so braces in them do not
count. Skips *_test.cpp, tools/bench (benchmark mains are long by nature) and build trees.

    tools/check_function_size.py [--max-lines N] DIR_OR_FILE...

Prints `file:line: name: N lines (limit M)` per function over the limit; exits 1 if there is any.
A function whose signature (its last three lines before the body) says
`NOLINT(readability-function-size)`, as clang-tidy reads it, is exempt: a kernel measured to be
faster in one piece, with the measurement named beside it.
No dependency beyond the Python standard library.
"""

import argparse
import os
import sys

SOURCE_SUFFIXES = (".cpp", ".cc", ".cxx", ".hpp", ".hh", ".hxx", ".h", ".ipp", ".inl")
SKIPPED_DIRS = {".git", "_deps", "CMakeFiles", "node_modules"}
# Words that may stand between a function's parameter list and its body.
SPECIFIERS = {"const", "volatile", "noexcept", "override", "final", "mutable", "constexpr", "consteval", "try", "&",
              "&&"}
# Words whose parenthesised group is not a parameter list.
NON_PARAMETER_GROUPS = {"noexcept", "throw", "__attribute__", "alignas", "decltype", "__declspec", "requires"}
PUNCTUATORS = ("->*", "<<=", ">>=", "...", "::", "->", "++", "--", "<<", "<=", ">=", "==", "!=", "&&", "||", "+=",
               "-=", "*=", "/=", "%=", "&=", "|=", "^=", ".*", "##")


def in_benchmarks(path):
    """True under tools/bench."""
    parts = os.path.abspath(path).split(os.sep)
    return any(a == "tools" and b == "bench" for a, b in zip(parts, parts[1:]))


def skipped_file(path):
    """True for what is not checked: unit tests, benchmarks, other languages."""
    return not path.endswith(SOURCE_SUFFIXES) or path.endswith("_test.cpp") or in_benchmarks(path)


def skipped_dir(parent, name):
    """True for build trees (judged below the given roots only), .git and tools/bench."""
    path = os.path.join(parent, name)
    return (name in SKIPPED_DIRS or name == "build" or name.startswith(("build-", "build_", "cmake-build")) or
            os.path.exists(os.path.join(path, "CMakeCache.txt")) or in_benchmarks(path))


def tokenize(text):
    """(text, line) tokens; literals become one "<literal>" token, comments and directives vanish."""
    tokens = []
    i, n, line = 0, len(text), 1
    at_line_start = True
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
            at_line_start = True
            continue
        if c in " \t\r\f\v":
            i += 1
            continue
        if c == "\\" and i + 1 < n and text[i + 1] == "\n":  # line continuation
            i += 2
            line += 1
            continue
        if c == "#" and at_line_start:  # a directive, with its continuation lines
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    line += 1
                    i += 1
                elif text.startswith("/*", i):
                    end = text.find("*/", i + 2)
                    end = n if end < 0 else end + 2
                    line += text.count("\n", i, end)
                    i = end
                    continue
                elif text.startswith("//", i):
                    while i < n and text[i] != "\n":
                        i += 1
                    break
                i += 1
            continue
        at_line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    line += 1
                    i += 1
                i += 1
            continue
        if text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            line += text.count("\n", i, end)
            i = end
            continue
        if c.isalpha() or c == "_":
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            word = text[i:j]
            if j < n and text[j] == '"' and word in ("R", "u8R", "uR", "UR", "LR"):
                i, line = skip_raw_string(text, j, line)
                tokens.append(("<literal>", line))
                continue
            if j < n and text[j] in "'\"" and word in ("u8", "u", "U", "L"):
                i = j  # the literal's prefix: the literal follows
                continue
            tokens.append((word, line))
            i = j
            continue
        if c.isdigit() or (c == "." and i + 1 < n and text[i + 1].isdigit()):
            # A pp-number, digit separators (1'000) and exponents with their sign included.
            j = i + 1
            while j < n:
                d = text[j]
                if d in "+-" and text[j - 1] in "eEpP":
                    j += 1
                elif d.isalnum() or d in "._":
                    j += 1
                elif d == "'" and j + 1 < n and text[j + 1].isalnum():
                    j += 1
                else:
                    break
            tokens.append(("<literal>", line))
            i = j
            continue
        if c in "'\"":
            j = i + 1
            while j < n and text[j] != c:
                if text[j] == "\\":
                    if j + 1 < n and text[j + 1] == "\n":
                        line += 1
                    j += 1
                elif text[j] == "\n":  # unterminated: stop at the end of the line
                    break
                j += 1
            tokens.append(("<literal>", line))
            i = j + 1 if j < n and text[j] == c else j
            continue
        for p in PUNCTUATORS:
            if text.startswith(p, i):
                tokens.append((p, line))
                i += len(p)
                break
        else:
            tokens.append((c, line))
            i += 1
    return tokens


def skip_raw_string(text, quote, line):
    """Index after the raw string whose opening quote is at `quote`, and the line it ends on."""
    open_paren = text.find("(", quote)
    if open_paren < 0:
        return len(text), line
    closing = ")" + text[quote + 1:open_paren] + '"'
    end = text.find(closing, open_paren)
    end = len(text) if end < 0 else end + len(closing)
    return end, line + text.count("\n", quote, end)


def strip_template_heads(head):
    """`head` without its leading `template <...>` groups and attributes."""
    i = 0
    while i < len(head):
        if head[i] == "template" and i + 1 < len(head) and head[i + 1] == "<":
            depth, i = 0, i + 1
            while i < len(head):
                t = head[i]
                depth += t.count("<") if t in ("<", "<<") else 0
                depth -= 2 if t == ">>" else 1 if t == ">" else 0
                i += 1
                if depth <= 0:
                    break
        elif head[i] == "[" and i + 1 < len(head) and head[i + 1] == "[":
            while i < len(head) and not (head[i] == "]" and i + 1 < len(head) and head[i + 1] == "]"):
                i += 1
            i += 2
        else:
            break
    return head[i:]


def matching_open(head, close):
    """Index of the '(' or '[' that the ')' or ']' at `close` closes, or -1."""
    pair = {")": "(", "]": "["}[head[close]]
    depth = 0
    for k in range(close, -1, -1):
        if head[k] == head[close]:
            depth += 1
        elif head[k] == pair:
            depth -= 1
            if depth == 0:
                return k
    return -1


def parameter_list_before_body(head):
    """(open, close) of the parenthesised group that a body following `head` would belong to, or
    None: the last ')' before the body, skipping specifiers, noexcept(...), attributes and a
    trailing return type."""
    k = len(head) - 1
    while k >= 0:
        t = head[k]
        if t == ")":
            start = matching_open(head, k)
            if start < 0:
                return None
            if start > 0 and head[start - 1] in NON_PARAMETER_GROUPS:
                k = start - 2
                continue
            return start, k
        if t in SPECIFIERS:
            k -= 1
            continue
        if t == "]" and k > 0 and head[k - 1] == "]":  # [[attribute]]
            while k > 0 and not (head[k] == "[" and head[k - 1] == "["):
                k -= 1
            k -= 2
            continue
        # A trailing return type: everything back to '->'.
        arrow = next((a for a in range(k, -1, -1) if head[a] == "->"), -1)
        if arrow > 0 and head[arrow - 1] in SPECIFIERS | {")"}:
            k = arrow - 1
            continue
        return None
    return None


def is_lambda(head):
    """True if a brace after `head` opens a lambda's body."""
    if head and head[-1] == "]":
        return not (len(head) > 1 and head[-2] == "]")  # `[&] {`, not `[[attr]]`
    group = parameter_list_before_body(head)
    if group is None or group[0] == 0 or head[group[0] - 1] != "]":
        return False
    return head[max(0, group[0] - 3):group[0]] != ["operator", "[", "]"]


def function_name(head):
    """The (qualified) name before the parameter list, for the report."""
    core = strip_template_heads(head)
    if is_lambda(core):
        return "lambda"
    depth = 0
    for k, t in enumerate(core):
        if t == "(":
            if depth == 0 and k > 0 and core[k - 1] not in NON_PARAMETER_GROUPS:
                return qualified_name(core, k)
            depth += 1
        elif t == ")":
            depth -= 1
    return "?"


def qualified_name(core, paren):
    """The name that ends before core[paren], with its qualification: `ns::Class<T>::name`."""
    if core[paren - 1] == "operator" and core[paren + 1:paren + 2] == [")"]:
        start, end = paren - 1, paren + 2  # operator()
    else:
        start, end = paren - 1, paren
        window = core[max(0, paren - 4):paren]
        if "operator" in window:  # operator<, operator==, operator[] ...
            start = max(0, paren - 4) + window.index("operator")
    if start > 0 and core[start - 1] == "~":
        start -= 1
    while start >= 2 and core[start - 1] == "::":
        k = start - 2
        if core[k] == ">":  # Class<T>::name
            depth = 0
            while k >= 0:
                depth += 1 if core[k] == ">" else -1 if core[k] == "<" else 0
                if depth == 0:
                    break
                k -= 1
            k -= 1
        if k < 0 or not (core[k][0].isalnum() or core[k][0] == "_"):
            break
        start = k
    return "".join(core[start:end])


def classify(head):
    """What a '{' after the declaration `head` (outside any function) opens: 'function', 'scope'
    (namespace, class, linkage block) or 'init' (a braced initializer)."""
    if is_lambda(head):
        return "function"
    core = strip_template_heads(head)
    if "namespace" in core or core == ["extern", "<literal>"]:
        return "scope"
    depth = 0
    for k, t in enumerate(core):
        if t in ("(", "["):
            depth += 1
        elif t in (")", "]"):
            depth -= 1
        elif depth == 0 and t in ("class", "struct", "union", "enum"):
            return "scope"
        elif depth == 0 and t == "=" and core[k - 1:k] != ["operator"]:
            return "init"
    group = parameter_list_before_body(core)
    if group is not None:
        return "function"
    # A constructor's member initializers: `Foo() : a_(x), b_{y} {`. The body follows ')' or '}';
    # a brace after a name initializes a member.
    depth, params_seen = 0, False
    for t in core:
        if t in ("(", "["):
            depth += 1
        elif t in (")", "]"):
            depth -= 1
            params_seen = params_seen or depth == 0
        elif t == ":" and depth == 0 and params_seen:
            return "function" if core[-1] in (")", "}") else "init"
    return "init"


def innermost_open(head):
    """Index of the last '(' or '[' in `head` not closed yet, or -1."""
    depth = 0
    for k in range(len(head) - 1, -1, -1):
        if head[k] in (")", "]"):
            depth += 1
        elif head[k] in ("(", "["):
            if depth == 0:
                return k
            depth -= 1
    return -1


def long_functions(path, max_lines):
    """(line, name, length) of each function in `path` longer than `max_lines`."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    tokens = tokenize(text)
    lines = text.splitlines()
    exempt = lambda brace_line: any("NOLINT(readability-function-size)" in lines[i]
                                    for i in range(max(0, brace_line - 3), min(brace_line, len(lines))))
    found = []
    # Frames: [kind, head tokens, start line, name]; the bottom one is the file.
    stack = [["scope", [], 0, ""]]
    function_depth = 0  # frames from the outermost function's body up
    for text, line in tokens:
        top = stack[-1]
        if function_depth:
            if text == "{":
                stack.append(["block", None, line, ""])
                function_depth += 1
            elif text == "}":
                frame = stack.pop()
                function_depth -= 1
                if function_depth == 0:
                    length = line - frame[2]
                    if length > max_lines and not exempt(frame[2]):
                        found.append((frame[2], frame[3], length))
                    # After a lambda its declaration goes on (`f([] {...});`), after a function not.
                    stack[-1][1] = stack[-1][1] + ["}"] if frame[3] == "lambda" else []
            continue
        head = top[1]
        if text == "{":
            decl = head[innermost_open(head) + 1:]  # inside a call or a default argument: its last part
            if len(decl) < len(head):
                kind = "function" if is_lambda(decl) else "init"  # only a lambda has a body there
            else:
                kind = classify(head)
            if kind == "function":
                stack.append(["function", None, line, function_name(decl)])
                function_depth = 1
            else:
                stack.append([kind, [], line, ""])
        elif text == "}":
            if len(stack) > 1:
                frame = stack.pop()
                if frame[0] == "init":
                    stack[-1][1].append("}")
                else:
                    stack[-1][1] = []
        elif text == ";":
            top[1] = []
        elif text == ":" and head[-1:] and head[-1] in ("public", "private", "protected"):
            top[1] = []
        else:
            head.append(text)
    return found


def source_files(roots):
    """The C++ files to check under `roots` (directories or files), in a stable order."""
    for root in roots:
        if os.path.isfile(root):
            if not skipped_file(root):
                yield root
            continue
        for directory, subdirs, files in os.walk(root):
            subdirs[:] = sorted(d for d in subdirs if not skipped_dir(directory, d))
            for name in sorted(files):
                path = os.path.join(directory, name)
                if not skipped_file(path):
                    yield path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="+", help="directories or files to scan")
    parser.add_argument("--max-lines", type=int, default=100, help="longest body allowed (default 100)")
    args = parser.parse_args(argv)
    missing = [p for p in args.paths if not os.path.exists(p)]
    if missing:
        parser.error("no such file or directory: " + ", ".join(missing))
    over = 0
    for path in source_files(args.paths):
        for line, name, length in long_functions(path, args.max_lines):
            print(f"{path}:{line}: {name}: {length} lines (limit {args.max_lines})")
            over += 1
    if over:
        print(f"{over} function(s) over {args.max_lines} lines: split them into named steps (CONTRIBUTING.md)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
