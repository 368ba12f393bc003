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


def explain(doc, serve, resolver):
    """The most relevant error, found in the branch of the oneOf that the response's op selects."""
    branch = None
    if isinstance(doc, dict):
        branch = "error_response" if doc.get("ok") is False else f"{doc.get('op')}_response"
    if branch not in serve["$defs"]:
        return "not a response object of any known op"
    sub = jsonschema.Draft202012Validator({"$ref": serve["$id"] + "#/$defs/" + branch}, resolver=resolver)
    best = jsonschema.exceptions.best_match(sub.iter_errors(doc))
    if best.validator == "anyOf" and list(best.absolute_path) == ["plan"]:
        # full or lean plan: explain against the one its sampled arrays select
        lean = "trajectory" not in doc["plan"]
        ref = serve["$id"] + "#/$defs/lean_plan" if lean else serve["$id"].rsplit("/", 1)[0] + "/plan.schema.json"
        plan_validator = jsonschema.Draft202012Validator({"$ref": ref}, resolver=resolver)
        inner = jsonschema.exceptions.best_match(plan_validator.iter_errors(doc["plan"]))
        if inner is not None:
            best = inner
            best.path.appendleft("plan")
    path = "/".join(str(p) for p in best.absolute_path)
    return f"{branch}: {best.message[:300]} (at /{path})"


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
            if not validator.is_valid(doc):
                bad += 1
                if bad <= 5:
                    print(f"{name}:{n}: {explain(doc, serve, resolver)}; line starts {line[:160]}")
    print(f"validate_serve: {checked} responses, {bad} invalid")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
