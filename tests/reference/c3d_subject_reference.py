"""The subject's measures of the Plug-in Gait test files, read with the `c3d` package
(https://pypi.org/project/c3d/, 0.6.0), independently of gaitkit's C3D reader: what
`gaitkit import-c3d --legs-out` must write (body mass in kg; height and leg lengths
converted from the files' mm to m). Run once:

    pip install c3d==0.6.0
    python3 tests/reference/c3d_subject_reference.py > tests/reference/c3d_subject_expected.json
"""

import json
import pathlib

import c3d

ROOT = pathlib.Path(__file__).resolve().parents[2]
FILES = ["PiG_Motion3_FF.c3d", "PiG_Motion-FlatFoot-Full.c3d"]

out = {"source": "c3d " + c3d.__version__, "files": {}}
for name in FILES:
    with open(ROOT / "tests/data/c3d" / name, "rb") as f:
        reader = c3d.Reader(f)
        group = reader.get("PROCESSING")
        value = lambda key: float(group.get(key.upper()).float_value)
        out["files"][name] = {
            "subject": reader.get("SUBJECTS").get("NAMES").string_array.tolist()[0].strip(),
            "body_mass_kg": value("Bodymass"),
            "height_m": value("Height") / 1000.0,
            "leg_length_m": {"L": value("LLegLength") / 1000.0, "R": value("RLegLength") / 1000.0},
        }
print(json.dumps(out, indent=2, sort_keys=True))
