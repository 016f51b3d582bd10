"""The public API of one crate, one line per item, from rustdoc's JSON (`--output-format json`).

Usage: python3 tests/api/listing.py target/doc/CRATE.json > api/CRATE.txt

Every item reachable from the crate's root: modules, functions with their signatures, structs
with their public fields, enums with their variants, traits with their methods, constants,
type aliases, re-exports, the methods of inherent impls, and the traits each type implements
(blanket and auto-trait impls left out: they follow from the rest). Sorted, so that a change to
the API is a change of lines in review.
"""
import json
import sys

doc = json.load(open(sys.argv[1]))
index = doc["index"]


def item(i):
    return index.get(str(i))


def path_args(args):
    if not args:
        return ""
    if "angle_bracketed" in args:
        parts = []
        for a in args["angle_bracketed"]["args"]:
            if "type" in a:
                parts.append(ty(a["type"]))
            elif "lifetime" in a:
                parts.append(a["lifetime"])
            elif "const" in a:
                parts.append(a["const"].get("expr", "_"))
        for c in args["angle_bracketed"].get("constraints", []):
            binding = c.get("binding", {})
            if "equality" in binding:
                value = binding["equality"]
                value = ty(value["type"]) if "type" in value else str(value)
                parts.append(f"{c['name']} = {value}")
            else:
                parts.append(f"{c['name']}: {bounds(binding.get('constraint', []))}")
        return "<" + ", ".join(parts) + ">" if parts else ""
    if "parenthesized" in args:
        p = args["parenthesized"]
        out = "(" + ", ".join(ty(t) for t in p["inputs"]) + ")"
        if p.get("output"):
            out += " -> " + ty(p["output"])
        return out
    return ""


def bounds(bs):
    out = []
    for b in bs:
        if "trait_bound" in b:
            t = b["trait_bound"]["trait"]
            modifier = "?" if b["trait_bound"].get("modifier") == "maybe" else ""
            out.append(modifier + t["path"] + path_args(t.get("args")))
        elif "outlives" in b:
            out.append(b["outlives"])
        elif "use" in b:
            out.append("use<…>")
    return " + ".join(out)


def ty(t):
    if t is None:
        return "()"
    (kind, v), = t.items()
    if kind == "primitive":
        return v
    if kind == "generic":
        return v
    if kind == "resolved_path":
        return v["path"] + path_args(v.get("args"))
    if kind == "borrowed_ref":
        lt = (v["lifetime"] + " ") if v.get("lifetime") else ""
        return "&" + lt + ("mut " if v["is_mutable"] else "") + ty(v["type"])
    if kind == "raw_pointer":
        return ("*mut " if v["is_mutable"] else "*const ") + ty(v["type"])
    if kind == "slice":
        return "[" + ty(v) + "]"
    if kind == "array":
        return "[" + ty(v["type"]) + "; " + v["len"] + "]"
    if kind == "tuple":
        return "(" + ", ".join(ty(x) for x in v) + ("," if len(v) == 1 else "") + ")"
    if kind == "impl_trait":
        return "impl " + bounds(v)
    if kind == "dyn_trait":
        traits = [p["trait"]["path"] + path_args(p["trait"].get("args")) for p in v["traits"]]
        lt = [v["lifetime"]] if v.get("lifetime") else []
        return "dyn " + " + ".join(traits + lt)
    if kind == "qualified_path":
        trait = v.get("trait")
        trait = trait["path"] if trait else "_"
        return f"<{ty(v['self_type'])} as {trait}>::{v['name']}"
    if kind == "function_pointer":
        sig = v["sig"]
        return "fn(" + ", ".join(ty(i[1]) for i in sig["inputs"]) + ")" + (
            " -> " + ty(sig["output"]) if sig.get("output") else "")
    if kind == "infer":
        return "_"
    if kind == "pat":
        return ty(v["type"])
    return kind


def generics(g):
    params = []
    for p in g.get("params", []):
        k = p["kind"]
        if "type" in k:
            if k["type"].get("is_synthetic"):
                continue
            b = bounds(k["type"]["bounds"])
            params.append(p["name"] + (": " + b if b else ""))
        elif "lifetime" in k:
            params.append(p["name"])
        elif "const" in k:
            params.append(f"const {p['name']}: {ty(k['const']['type'])}")
    return "<" + ", ".join(params) + ">" if params else ""


def signature(name, f):
    sig = f["sig"]
    inputs = []
    for arg, t in sig["inputs"]:
        if arg == "self":
            text = ty(t)
            inputs.append({"Self": "self", "&Self": "&self", "&mut Self": "&mut self"}.get(text, "self: " + text))
        else:
            inputs.append(f"{arg}: {ty(t)}")
    out = f" -> {ty(sig['output'])}" if sig.get("output") else ""
    header = f.get("header", {})
    prefix = ("const " if header.get("is_const") else "") + ("unsafe " if header.get("is_unsafe") else "")
    return f"{prefix}fn {name}{generics(f['generics'])}({', '.join(inputs)}){out}"


lines = set()
seen = set()


def visit(i, path):
    it = item(i)
    if it is None or it["crate_id"] != 0:
        return
    key = (i, path)
    if key in seen:
        return
    seen.add(key)
    (kind, v), = it["inner"].items()
    name = it["name"]
    here = f"{path}::{name}" if name else path
    if kind == "module":
        lines.add(f"mod {here}")
        for c in v["items"]:
            visit(c, here)
    elif kind == "use":
        target = item(v["id"]) if v.get("id") is not None else None
        if target is not None and target["crate_id"] == 0 and not v["is_glob"]:
            # A re-export of this crate's own item: listed where it is re-exported.
            visit_renamed(v["id"], path, v["name"])
        else:
            lines.add(f"pub use {path}::{v['name']} = {v['source']}" + ("::*" if v["is_glob"] else ""))
    elif kind == "function":
        lines.add(f"{path}::{signature(name, v)}")
    elif kind == "struct":
        lines.add(f"struct {here}{generics(v['generics'])}")
        k = v["kind"]
        if "plain" in k:
            for f in k["plain"]["fields"]:
                field = item(f)
                lines.add(f"struct {here} field {field['name']}: {ty(field['inner']['struct_field'])}")
            if k["plain"].get("has_stripped_fields"):
                lines.add(f"struct {here} has private fields")
        elif "tuple" in k:
            shown = [ty(item(f)["inner"]["struct_field"]) if f is not None else "_" for f in k["tuple"]]
            lines.add(f"struct {here}({', '.join(shown)})")
        impls(here, v["impls"])
    elif kind == "enum":
        lines.add(f"enum {here}{generics(v['generics'])}")
        for var in v["variants"]:
            variant = item(var)
            vk = variant["inner"]["variant"]["kind"]
            shape = ""
            if isinstance(vk, dict) and "tuple" in vk:
                shape = "(" + ", ".join(ty(item(f)["inner"]["struct_field"]) if f is not None else "_" for f in vk["tuple"]) + ")"
            elif isinstance(vk, dict) and "struct" in vk:
                shape = " { " + ", ".join(f"{item(f)['name']}: {ty(item(f)['inner']['struct_field'])}" for f in vk["struct"]["fields"]) + " }"
            lines.add(f"enum {here} variant {variant['name']}{shape}")
        impls(here, v["impls"])
    elif kind == "trait":
        lines.add(f"trait {here}{generics(v['generics'])}")
        for m in v["items"]:
            member = item(m)
            (mk, mv), = member["inner"].items()
            if mk == "function":
                default = " (provided)" if mv.get("has_body") else ""
                lines.add(f"trait {here} {signature(member['name'], mv)}{default}")
            elif mk == "assoc_type":
                lines.add(f"trait {here} type {member['name']}")
            elif mk == "assoc_const":
                lines.add(f"trait {here} const {member['name']}: {ty(mv['type'])}")
    elif kind == "constant":
        lines.add(f"const {here}: {ty(v['type'])}")
    elif kind == "static":
        lines.add(f"static {here}: {ty(v['type'])}")
    elif kind == "type_alias":
        lines.add(f"type {here}{generics(v['generics'])} = {ty(v['type'])}")
    elif kind == "macro":
        lines.add(f"macro {here}!")


def visit_renamed(i, path, name):
    it = item(i)
    if it["inner"].get("module") is not None:
        lines.add(f"pub use {path}::{name} (module {it['name']})")
        return
    original = it["name"]
    it = dict(it, name=name)
    index[f"renamed-{i}-{path}-{name}"] = it
    visit(f"renamed-{i}-{path}-{name}", path)
    if original != name:
        lines.add(f"pub use {path}::{name} (renamed from {original})")


AUTO = {"Send", "Sync", "Unpin", "UnwindSafe", "RefUnwindSafe", "Freeze"}


def impls(here, ids):
    for i in ids:
        imp = item(i)
        if imp is None:
            continue
        v = imp["inner"]["impl"]
        if v.get("blanket_impl") is not None or v.get("is_synthetic"):
            continue
        trait = v.get("trait")
        if trait is not None:
            if trait["path"] in AUTO:
                continue
            lines.add(f"impl {trait['path']}{path_args(trait.get('args'))} for {here}")
            continue
        for m in v["items"]:
            member = item(m)
            if member is None or member.get("visibility") != "public":
                continue
            (mk, mv), = member["inner"].items()
            if mk == "function":
                lines.add(f"impl {here} {signature(member['name'], mv)}")
            elif mk == "assoc_const":
                lines.add(f"impl {here} const {member['name']}: {ty(mv['type'])}")


root = item(doc["root"])
visit(doc["root"], "")
for line in sorted(l.lstrip(":") for l in lines):
    print(line.replace(" ::", " ").replace("mod ::", "mod "))
