"""Standalone half of tests/blender/evaluator.rs (run by it with python3, no Blender):

    python3 evaluate_cases.py POSESPACE_SETUP_DIR CASES_JSON OUT_JSON

CASES_JSON: {"cases": [{"setup": TEXT, "poses": [[...], ...]}], "channels": [{"q": [w, x, y, z],
"channel": C, "order": O}], "compose": [{"values": {C: degrees}, "order": O}]}. Evaluates each case's
poses in order with one Evaluator (so the walk from the last simplex is exercised), reads each
channel off each rotation, composes each set of channel values, parses each "bad" setup text (each
must raise SetupError) and writes the results.
"""

import json
import sys

sys.path.insert(0, sys.argv[1])

import posespace_setup  # noqa: E402

with open(sys.argv[2]) as f:
    spec = json.load(f)

out = {"cases": [], "channels": [], "compose": [], "refusals": []}
for case in spec["cases"]:
    setups = posespace_setup.parse_setups(case["setup"], "case")
    runtime = posespace_setup.Evaluator(setups[0])
    out["cases"].append({"shapes": setups[0].shapes, "weights": [runtime.weights(p) for p in case["poses"]]})
for c in spec["channels"]:
    out["channels"].append(posespace_setup.channel_from_rotation(tuple(c["q"]), c["channel"], c["order"]))
for c in spec["compose"]:
    out["compose"].append(list(posespace_setup.rotation_from_channels(c["values"], c["order"])))

for text in spec.get("bad", []):
    try:
        posespace_setup.parse_setups(text, "bad.json")
        out["refusals"].append(None)
    except posespace_setup.SetupError as e:
        out["refusals"].append(str(e))

with open(sys.argv[3], "w") as f:
    json.dump(out, f)
