#!/usr/bin/python3
"""Validates `throwkit serve` response lines against schema/serve.schema.json.

usage: validate_serve.py SCHEMA_DIR FILE.jsonl [FILE.jsonl ...]

Every non-empty line of every file must be one JSON object valid against serve.schema.json (JSON
Schema 2020-12, python3-jsonschema). The plan objects it holds are checked against
SCHEMA_DIR/plan.schema.json, referenced by "$ref": "plan.schema.json". When that file is missing
(a tree without the plan schema) the plan fields are checked only as present, and a note says so.
Exit 0: all valid; 1: a line is invalid (the first errors are printed with the line number);
2: usage or unreadable schema.
"""
import json
import pathlib
import sys

import jsonschema


def plan_stub(serve_schema):
    """A permissive stand-in for plan.schema.json with every property the serve schema refers to."""
    names = set()

    def walk(node):
        if isinstance(node, dict):
            ref = node.get("$ref", "")
            prefix = "plan.schema.json#/properties/"
            if ref.startswith(prefix):
                names.add(ref[len(prefix):])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(serve_schema)
    return {"type": "object", "properties": {n: {} for n in sorted(names)}}


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    schema_dir = pathlib.Path(argv[1])
    try:
        serve = json.loads((schema_dir / "serve.schema.json").read_text())
    except (OSError, ValueError) as e:
        print(f"validate_serve: cannot read {schema_dir / 'serve.schema.json'}: {e}", file=sys.stderr)
        return 2
    jsonschema.Draft202012Validator.check_schema(serve)
    plan_uri = serve["$id"].rsplit("/", 1)[0] + "/plan.schema.json"
    plan_file = schema_dir / "plan.schema.json"
    if plan_file.exists():
        plan = json.loads(plan_file.read_text())
        jsonschema.Draft202012Validator.check_schema(plan)
    else:
        print(f"validate_serve: note: {plan_file} missing; plan fields checked for presence only")
        plan = plan_stub(serve)
    store = {plan_uri: plan, serve["$id"]: serve}
    if "$id" in plan:
        store[plan["$id"]] = plan
    resolver = jsonschema.RefResolver(base_uri=serve["$id"], referrer=serve, store=store)
    validator = jsonschema.Draft202012Validator(serve, resolver=resolver)
    bad = checked = 0
    for name in argv[2:]:
        for n, line in enumerate(pathlib.Path(name).read_text().splitlines(), 1):
            if not line.strip():
                continue
            checked += 1
            try:
                doc = json.loads(line)
            except ValueError as e:
                print(f"{name}:{n}: not JSON: {e}")
                bad += 1
                continue
            errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
            if errors:
                bad += 1
                if bad <= 5:
                    best = jsonschema.exceptions.best_match(errors)
                    path = "/".join(str(p) for p in best.absolute_path)
                    print(f"{name}:{n}: {best.message} (at /{path}); line starts {line[:160]}")
    print(f"validate_serve: {checked} responses, {bad} invalid")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
