#!/usr/bin/env python3
"""swap's reader of its own IDL: one parser for the message definitions, two products.

    swap_idl.py wire-check --out DIR [-I DIR] FILE.idl...   C++ that checks a sample's CDR bytes
                                                            before fastcdr decodes them, and the
                                                            names of every enum's values
    swap_idl.py schema TYPE [-I DIR] FILE.idl...            the flattened IDL text of one type and
                                                            everything it uses (MCAP's omgidl)
    swap_idl.py px4-hashes --out DIR [-I DIR] FILE.idl...   PX4's message format hash of each struct
                                                            (the firmware's compatibility check)
    swap_idl.py schemas --out DIR [-I DIR] FILE.idl...      idl_schemas.{hpp,cpp}: every struct's
                                                            flattened IDL, for recordings and Foxglove

The wire check walks a serialized sample (the 4-byte encapsulation, then plain CDR of @final
types, as Fast DDS 2.9.1 writes them) without allocating: every length must fit in the bytes
left (at the smallest size its elements can have), booleans are 0 or 1, enum values are
declared ones, strings are NUL-terminated UTF-8. So a decode that follows can neither throw nor
allocate more than a small multiple of the payload. Understands the subset swap's IDL uses:
modules, @final structs (@key members), enums, constants (skipped), primitive types, strings,
sequences and fixed arrays.
"""

import argparse
import os
import re
import sys

PRIMITIVES = {  # IDL name -> wire size
    "boolean": 1, "octet": 1, "char": 1, "int8": 1, "uint8": 1,
    "short": 2, "unsigned short": 2, "int16": 2, "uint16": 2,
    "long": 4, "unsigned long": 4, "int32": 4, "uint32": 4, "float": 4,
    "long long": 8, "unsigned long long": 8, "int64": 8, "uint64": 8, "double": 8,
}


class IdlError(Exception):
    pass


class Type:
    """kind: prim | string | enum | struct | sequence | array"""

    def __init__(self, kind, name=None, elem=None, count=None, size=None):
        self.kind, self.name, self.elem, self.count, self.size = kind, name, elem, count, size


class Struct:
    def __init__(self, scoped, members, annotations, source):
        self.scoped, self.members, self.annotations, self.source = scoped, members, annotations, source


class Enum:
    def __init__(self, scoped, values, source):
        self.scoped, self.values, self.source = scoped, values, source


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


class Parser:
    def __init__(self, include_dirs):
        self.include_dirs = include_dirs
        self.definitions = {}  # scoped name -> Struct | Enum, in declaration order
        self.order = []
        self.seen_files = set()

    def parse_file(self, path):
        path = os.path.abspath(path)
        if path in self.seen_files:
            return
        self.seen_files.add(path)
        with open(path) as f:
            raw = f.read()
        text = []
        for line in strip_comments(raw).splitlines():
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if m:
                self.parse_file(self.find_include(m.group(1), os.path.dirname(path)))
            elif not line.lstrip().startswith("#"):
                text.append(line)
        self.parse_text("\n".join(text), path)

    def find_include(self, name, here):
        for d in [here] + self.include_dirs:
            p = os.path.join(d, name)
            if os.path.exists(p):
                return p
        raise IdlError(f"include '{name}' not found in {[here] + self.include_dirs}")

    def parse_text(self, text, source):
        tokens = re.findall(r"::|[A-Za-z_][A-Za-z0-9_]*|@[A-Za-z_]+(?:\([^)]*\))?|-?\d+|[{}<>;,=\[\]()]|\S", text)
        self.tokens, self.pos, self.source = tokens, 0, source
        self.parse_scope([])
        if self.pos != len(self.tokens):
            raise IdlError(f"{source}: unexpected '{self.tokens[self.pos]}'")

    def peek(self, k=0):
        return self.tokens[self.pos + k] if self.pos + k < len(self.tokens) else None

    def next(self, expect=None):
        t = self.peek()
        if t is None or (expect is not None and t != expect):
            raise IdlError(f"{self.source}: expected '{expect}', got '{t}'")
        self.pos += 1
        return t

    def parse_scope(self, scope):
        while self.peek() not in (None, "}"):
            annotations = []
            while self.peek().startswith("@"):
                annotations.append(self.next())
            t = self.next()
            if t == "module":
                name = self.next()
                self.next("{")
                self.parse_scope(scope + [name])
                self.next("}")
                self.next(";")
            elif t == "struct":
                self.parse_struct(scope, annotations)
            elif t == "enum":
                self.parse_enum(scope)
            elif t == "const":
                while self.next() != ";":
                    pass
            else:
                raise IdlError(f"{self.source}: unsupported '{t}' in module {'::'.join(scope)}")

    def add(self, definition):
        if definition.scoped in self.definitions:
            raise IdlError(f"{self.source}: {definition.scoped} defined twice")
        self.definitions[definition.scoped] = definition
        self.order.append(definition.scoped)

    def parse_enum(self, scope):
        name = self.next()
        self.next("{")
        values = []
        while self.peek() != "}":
            values.append(self.next())
            if self.peek() == ",":
                self.next()
        self.next("}")
        self.next(";")
        self.add(Enum("::".join(scope + [name]), values, self.source))

    def parse_struct(self, scope, annotations):
        name = self.next()
        if "@final" not in annotations:
            raise IdlError(f"{self.source}: struct {name} must be @final (plain CDR on the wire)")
        self.next("{")
        members = []
        while self.peek() != "}":
            member_annotations = []
            while self.peek().startswith("@"):
                member_annotations.append(self.next())
            mtype = self.parse_type(scope)
            mname = self.next()
            if self.peek() == "[":
                self.next()
                count = int(self.next())
                self.next("]")
                mtype = Type("array", elem=mtype, count=count)
            self.next(";")
            members.append((mname, mtype, member_annotations))
        self.next("}")
        self.next(";")
        self.add(Struct("::".join(scope + [name]), members, annotations, self.source))

    def parse_type(self, scope):
        t = self.next()
        if t == "sequence":
            self.next("<")
            elem = self.parse_type(scope)
            if self.peek() == ",":
                raise IdlError(f"{self.source}: bounded sequences are not used in swap's IDL (dds/bounds.hpp)")
            self.next(">")
            return Type("sequence", elem=elem)
        if t == "string":
            return Type("string")
        if t == "unsigned":
            t += " " + self.next()
            if t == "unsigned long" and self.peek() == "long":
                t += " " + self.next()
        elif t == "long" and self.peek() == "long":
            t += " " + self.next()
        if t in PRIMITIVES:
            return Type("prim", name=t, size=PRIMITIVES[t])
        # A scoped or relative name of a struct or enum defined earlier.
        name = t
        while self.peek() == "::":
            self.next()
            name += "::" + self.next()
        for i in range(len(scope), -1, -1):
            candidate = "::".join(scope[:i] + [name]) if i else name
            if candidate in self.definitions:
                d = self.definitions[candidate]
                return Type("enum" if isinstance(d, Enum) else "struct", name=candidate)
        raise IdlError(f"{self.source}: unknown type '{name}'")


def min_wire(parser, t):
    """The fewest bytes an element of type t takes on the wire (alignment padding aside)."""
    if t.kind == "prim":
        return t.size
    if t.kind in ("string", "sequence", "enum"):
        return 4
    if t.kind == "array":
        return t.count * min_wire(parser, t.elem)
    return sum(min_wire(parser, mt) for _, mt, _ in parser.definitions[t.name].members)


def cname(scoped):
    return "walk_" + scoped.replace("::", "_")


def kind(t):
    return "WireField::kFloat" if t.name in ("float", "double") else "WireField::kInteger"


def walk_expr(parser, t, field, depth=0):
    """C++ that walks one value of type t; true when it is well-formed."""
    f = f'"{field}"'
    if t.kind == "prim":
        return f"w.boolean({f})" if t.name == "boolean" else f"w.primitive({t.size}, {f}, {kind(t)})"
    if t.kind == "string":
        return f"w.string({f})"
    if t.kind == "enum":
        return f"w.enumeration({len(parser.definitions[t.name].values)}, {f})"
    if t.kind == "struct":
        return f"w.inside({f}, {cname(t.name)}(w))"
    i = f"i{depth}"
    if t.kind == "array":
        if t.elem.kind == "prim" and t.elem.name != "boolean":
            return f"w.primitives({t.elem.size}, {t.count}, {f}, {kind(t.elem)})"
        body = walk_expr(parser, t.elem, field, depth + 1)
        return f"[&] {{ for (uint32_t {i} = 0; {i} < {t.count}; ++{i}) if (!w.at({i}, {body})) return false; return true; }}()"
    # sequence
    elem = t.elem
    if elem.kind == "prim" and elem.name != "boolean":
        return f"w.primitiveSequence({elem.size}, {f}, {kind(elem)})"
    body = walk_expr(parser, elem, field, depth + 1)
    n = f"n{depth}"
    return (f"[&] {{ uint32_t {n} = 0; if (!w.sequence({min_wire(parser, elem)}, {n}, {f})) return false; "
            f"for (uint32_t {i} = 0; {i} < {n}; ++{i}) if (!w.at({i}, {body})) return false; return true; }}()")


def cpp_type(scoped):
    return "::" + scoped


def wire_check(parser, out_dir, header_name, walker="cdr_walker.hpp"):
    structs = [parser.definitions[n] for n in parser.order if isinstance(parser.definitions[n], Struct)]
    os.makedirs(out_dir, exist_ok=True)
    hpp = ["// Generated by idl/swap_idl.py from idl/*.idl: do not edit.",
           "// wireError<T>(bytes, size): why a serialized sample of T is malformed, \"\" when it is not.",
           "// fieldMap<T>(bytes, size): where each value of a well-formed sample of T lies.",
           "#pragma once", "", "#include <cstddef>", "#include <cstdint>", "#include <string>", "#include <vector>",
           "", f'#include "{walker}"', ""]
    for s in structs:
        *ns, name = s.scoped.split("::")
        hpp.append(f"namespace {'::'.join(ns)} {{ class {name}; }}")
    hpp += ["", "namespace swap::msgs {", "",
            "template <class Message>", "std::string wireError(const uint8_t* data, std::size_t size);",
            "template <class Message>", "std::vector<WireField> fieldMap(const uint8_t* data, std::size_t size);", ""]
    for s in structs:
        hpp.append(f"template <> std::string wireError<{cpp_type(s.scoped)}>(const uint8_t* data, std::size_t size);")
        hpp.append(f"template <> std::vector<WireField> fieldMap<{cpp_type(s.scoped)}>(const uint8_t* data, std::size_t size);")
    hpp += ["", "}  // namespace swap::msgs", ""]
    cpp = ["// Generated by idl/swap_idl.py from idl/*.idl: do not edit.", f'#include "{header_name}"', "",
           "namespace swap::msgs {", "namespace {", ""]
    for s in structs:
        cpp.append(f"bool {cname(s.scoped)}(CdrWalker& w);")
    cpp.append("")
    for s in structs:
        exprs = [walk_expr(parser, mt, mn) for mn, mt, _ in s.members] or ["true"]
        cpp.append(f"bool {cname(s.scoped)}(CdrWalker& w) {{")
        cpp.append("  return " + "\n      && ".join(exprs) + ";")
        cpp.append("}")
    cpp += ["", "}  // namespace", ""]
    for s in structs:
        cpp.append(f"template <> std::string wireError<{cpp_type(s.scoped)}>(const uint8_t* data, std::size_t size) {{")
        cpp.append(f"  CdrWalker w(data, size);")
        cpp.append(f"  if (w.encapsulation() && {cname(s.scoped)}(w)) return \"\";")
        cpp.append(f"  return w.error();")
        cpp.append("}")
        cpp.append(f"template <> std::vector<WireField> fieldMap<{cpp_type(s.scoped)}>(const uint8_t* data, std::size_t size) {{")
        cpp.append(f"  std::vector<WireField> fields;")
        cpp.append(f"  CdrWalker w(data, size, &fields);")
        cpp.append(f"  if (!w.encapsulation() || !{cname(s.scoped)}(w)) fields.clear();")
        cpp.append(f"  return fields;")
        cpp.append("}")
    cpp += ["", "}  // namespace swap::msgs", ""]
    write_if_changed(os.path.join(out_dir, header_name), "\n".join(hpp))
    write_if_changed(os.path.join(out_dir, os.path.splitext(header_name)[0] + ".cpp"), "\n".join(cpp))


def enum_value_names(values):
    """Short names of an enum's values: the prefix they share dropped, lower case
    (MODE_HOLE_COVERAGE -> hole_coverage)."""
    parts = [v.split("_") for v in values]
    common = 0
    while all(len(p) > common + 1 for p in parts) and len({p[common] for p in parts}) == 1:
        common += 1
    return ["_".join(p[common:]).lower() for p in parts]


def enum_names(parser, out_dir):
    enums = [parser.definitions[n] for n in parser.order if isinstance(parser.definitions[n], Enum)]
    hpp = ["// Generated by idl/swap_idl.py from idl/*.idl: do not edit.",
           "// The one table of names of the IDL's enum values, as swap prints and parses them:",
           "// MissionMode::MODE_HOLE_COVERAGE is \"hole_coverage\" (the shared prefix dropped, lower case).",
           "#pragma once", "", "#include <optional>", "#include <string_view>", ""]
    headers = sorted({os.path.splitext(os.path.basename(e.source))[0] for e in enums})
    hpp += [f'#include "swap_msgs/{h}.h"' for h in headers] + ["", "namespace swap::msgs {", ""]
    cpp = ["// Generated by idl/swap_idl.py from idl/*.idl: do not edit.", '#include "enum_names.hpp"', "",
           "namespace swap::msgs {", ""]
    for e in enums:
        t = cpp_type(e.scoped)
        names = enum_value_names(e.values)
        hpp.append(f"/// The name of a {e.scoped.split('::')[-1]} value, \"?\" for one not declared.")
        hpp.append(f"std::string_view name({t} value);")
        hpp.append(f"/// The value of a name (\"{names[0]}\"), nothing for an unknown one.")
        hpp.append(f"std::optional<{t}> parse{e.scoped.split('::')[-1]}(std::string_view name);")
        hpp.append(f"inline constexpr int kCount{e.scoped.split('::')[-1]} = {len(e.values)};")
        hpp.append("")
        ns = "::" + "::".join(e.scoped.split("::")[:-1])
        table = ", ".join(f'"{n}"' for n in names)
        cpp.append(f"std::string_view name({t} value) {{")
        cpp.append(f"  static constexpr std::string_view names[] = {{{table}}};")
        cpp.append(f"  const auto i = static_cast<unsigned>(value);")
        cpp.append(f"  return i < {len(names)} ? names[i] : std::string_view(\"?\");")
        cpp.append("}")
        cpp.append(f"std::optional<{t}> parse{e.scoped.split('::')[-1]}(std::string_view name) {{")
        cpp.append(f"  for (unsigned i = 0; i < {len(names)}; ++i)")
        cpp.append(f"    if (swap::msgs::name(static_cast<{t}>(i)) == name) return static_cast<{t}>(i);")
        cpp.append(f"  return std::nullopt;")
        cpp.append("}")
        cpp.append("")
    hpp += ["}  // namespace swap::msgs", ""]
    cpp += ["}  // namespace swap::msgs", ""]
    write_if_changed(os.path.join(out_dir, "enum_names.hpp"), "\n".join(hpp))
    write_if_changed(os.path.join(out_dir, "enum_names.cpp"), "\n".join(cpp))


# IDL types as PX4's .msg files name them, for the firmware's message format hash.
MSG_TYPES = {"boolean": "bool", "octet": "uint8", "char": "char", "int8": "int8", "uint8": "uint8",
             "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64",
             "uint64": "uint64", "float": "float32", "double": "float64"}


def msg_fields(parser, struct):
    """The '<type>[N] <name>' lines of a struct's .msg definition, nested ones recursed, as PX4
    hashes them (Auterion px4-ros2-interface-lib message_compatibility_check)."""
    out = ""
    for name, t, _ in struct.members:
        count = ""
        if t.kind == "array":
            count, t = f"[{t.count}]", t.elem
        if t.kind == "prim":
            out += f"{MSG_TYPES[t.name]}{count} {name}\n"
        elif t.kind == "struct":
            nested = parser.definitions[t.name]
            out += f"{nested.scoped.split('::')[-1].rstrip('_')}{count} {name}\n" + msg_fields(parser, nested)
        else:
            raise IdlError(f"{struct.scoped}.{name}: no .msg type for a {t.kind}")
    return out


def fnv1a32(text):
    h = 0x811C9DC5
    for b in text.encode():
        h = ((h ^ b) * 0x01000193) & 0xFFFFFFFF
    return h


def px4_hashes(parser, out_dir):
    structs = [parser.definitions[n] for n in parser.order if isinstance(parser.definitions[n], Struct)]
    hpp = ["// Generated by idl/swap_idl.py from the bridge's PX4 IDL: do not edit.",
           "// PX4's message format hash of each message (FNV-1a 32 over its .msg field lines), which",
           "// the firmware answers on fmu/out/message_format_response for the layout it was built with.",
           "#pragma once", "", "#include <cstdint>", ""]
    for s in structs:
        *ns, name = s.scoped.split("::")
        hpp.append(f"namespace {'::'.join(ns)} {{ class {name}; }}")
    hpp += ["", "namespace swap::px4 {", "", "template <class Message>", "struct FormatHash;", ""]
    for s in structs:
        fields = msg_fields(parser, s)
        hpp.append(f"template <>")
        hpp.append(f"struct FormatHash<{cpp_type(s.scoped)}> {{")
        hpp.append(f"  static constexpr uint32_t value = 0x{fnv1a32(fields):08x}u;")
        hpp.append("};")
    hpp += ["", "}  // namespace swap::px4", ""]
    os.makedirs(out_dir, exist_ok=True)
    write_if_changed(os.path.join(out_dir, "format_hash.hpp"), "\n".join(hpp))


def type_text(t):
    if t.kind == "prim":
        return t.name
    if t.kind == "string":
        return "string"
    if t.kind in ("enum", "struct"):
        return t.name  # fully scoped, without the leading "::" Foxglove's IDL parser does not take
    if t.kind == "sequence":
        return f"sequence<{type_text(t.elem)}>"
    raise IdlError("arrays are written after the member name")


def schema(parser, type_name):
    """The flattened IDL of `type_name`: every definition it depends on, then itself, in modules."""
    if type_name not in parser.definitions:
        raise IdlError(f"no type {type_name}")
    needed, order = set(), []

    def visit(name):
        if name in needed:
            return
        needed.add(name)
        d = parser.definitions[name]
        if isinstance(d, Struct):
            for _, mt, _ in d.members:
                while mt.kind in ("sequence", "array"):
                    mt = mt.elem
                if mt.kind in ("struct", "enum"):
                    visit(mt.name)
        order.append(name)

    visit(type_name)
    out = []
    for name in order:
        d = parser.definitions[name]
        *ns, short = name.split("::")
        opening = " ".join(f"module {m} {{" for m in ns)
        closing = " ".join("};" for _ in ns)
        if isinstance(d, Enum):
            body = f"enum {short} {{ {', '.join(d.values)} }};"
        else:
            members = []
            for mn, mt, ann in d.members:
                prefix = "@key " if "@key" in ann else ""
                if mt.kind == "array":
                    members.append(f"  {prefix}{type_text(mt.elem)} {mn}[{mt.count}];")
                else:
                    members.append(f"  {prefix}{type_text(mt)} {mn};")
            body = "@final\nstruct " + short + " {\n" + "\n".join(members) + "\n};"
        out.append(f"{opening}\n{body}\n{closing}")
    return "\n".join(out) + "\n"


def cpp_raw(text):
    """A C++ raw string literal of `text` (no IDL text holds the delimiter)."""
    return f'R"swapidl({text})swapidl"'


def schemas(parser, out_dir):
    structs = [n for n in parser.order if isinstance(parser.definitions[n], Struct)]
    hpp = ["// Generated by idl/swap_idl.py from idl/*.idl: do not edit.",
           "// Each message type's IDL as one self-contained text (MCAP's `omgidl` schema encoding): the",
           "// definitions it uses, then itself, fully scoped, no preprocessor lines.",
           "#pragma once", "", "#include <string_view>", "", "namespace swap::msgs {", "",
           "/// The flattened IDL of a type by its scoped name (swap::msgs::sim::Clock); empty if unknown.",
           "std::string_view idlSchema(std::string_view type_name);", "", "}  // namespace swap::msgs", ""]
    cpp = ["// Generated by idl/swap_idl.py from idl/*.idl: do not edit.", '#include "idl_schemas.hpp"', "",
           "namespace swap::msgs {", "", "std::string_view idlSchema(std::string_view type_name) {"]
    for name in structs:
        cpp.append(f'  if (type_name == "{name}") return {cpp_raw(schema(parser, name))};')
    cpp += ["  return {};", "}", "", "}  // namespace swap::msgs", ""]
    write_if_changed(os.path.join(out_dir, "idl_schemas.hpp"), "\n".join(hpp))
    write_if_changed(os.path.join(out_dir, "idl_schemas.cpp"), "\n".join(cpp))


def write_if_changed(path, text):
    if os.path.exists(path):
        with open(path) as f:
            if f.read() == text:
                return
    with open(path, "w") as f:
        f.write(text)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    w = sub.add_parser("wire-check")
    w.add_argument("--out", required=True)
    w.add_argument("--header", default="wire_check.hpp")
    w.add_argument("--walker", default="cdr_walker.hpp", help="how the header includes cdr_walker.hpp")
    h = sub.add_parser("px4-hashes")
    h.add_argument("--out", required=True)
    s = sub.add_parser("schema")
    s.add_argument("type", help="scoped name, e.g. swap::msgs::sim::Clock")
    t = sub.add_parser("schemas")
    t.add_argument("--out", required=True)
    for q in (w, s, h, t):
        q.add_argument("-I", dest="include", action="append", default=[])
        q.add_argument("files", nargs="+")
    a = p.parse_args()
    parser = Parser(a.include)
    try:
        for f in a.files:
            parser.parse_file(f)
        if a.command == "wire-check":
            wire_check(parser, a.out, a.header, a.walker)
            if any(isinstance(d, Enum) for d in parser.definitions.values()):
                enum_names(parser, a.out)
        elif a.command == "px4-hashes":
            px4_hashes(parser, a.out)
        elif a.command == "schemas":
            schemas(parser, a.out)
        else:
            sys.stdout.write(schema(parser, a.type))
    except IdlError as e:
        sys.exit(f"swap_idl: {e}")


if __name__ == "__main__":
    main()
