"""The scene schema (`rotviz schema`) against every shipped scene, with the `jsonschema`
package: each preset and example is valid, and keys the reader refuses are refused here too."""

import json
import os
import subprocess
import tomllib
from pathlib import Path

import jsonschema
import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("ROTVIZ_BIN", str(ROOT / "target" / "debug" / "rotviz"))
SHIPPED = sorted([*ROOT.glob("scenes/*.toml"), *ROOT.glob("examples/**/*.toml")])


@pytest.fixture(scope="module")
def validator():
    text = subprocess.run([BIN, "schema"], check=True, capture_output=True, text=True).stdout
    schema = json.loads(text)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert (ROOT / "docs" / "scene.schema.json").read_text() == text
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_scene_is_valid(validator, path):
    scene = tomllib.loads(path.read_text())
    errors = [e.message for e in validator.iter_errors(scene)]
    assert errors == [], f"{path}: {errors}"


def test_there_are_shipped_scenes():
    assert len(SHIPPED) >= 20


BASE = {"body": {"half_extents": [1.0, 0.6, 0.3], "mass": 1.0}, "motion": {"type": "torque_free", "duration": 1.0}}


@pytest.mark.parametrize(
    "change, needle",
    [
        ({"figure": {"zom": 2.0}}, "'zom' was unexpected"),
        ({"figure": {"background": "red"}}, "'red'"),
        ({"figure": {"style": {"omega": {"color": "#12345"}}}}, "'#12345'"),
        ({"motion": {"type": "torque_free", "duration": 1.0, "steps": [["x", 90.0]]}}, "'steps'"),
        ({"motion": {"type": "spin", "duration": 1.0}}, "'spin'"),
        ({"output": {"size": [640, 360, 3]}}, "is too long"),
    ],
)
def test_mistakes_the_reader_refuses_are_invalid(validator, change, needle, tmp_path):
    scene = {**BASE, **change}
    messages = " | ".join(e.message for e in validator.iter_errors(scene))
    assert needle in messages, messages
    # The reader refuses the same file.
    path = tmp_path / "scene.toml"
    path.write_text("\n".join(_toml_lines(scene)) + "\n")
    valid = dict(BASE)
    (tmp_path / "valid.toml").write_text("\n".join(_toml_lines(valid)) + "\n")
    assert subprocess.run([BIN, "simulate", str(tmp_path / "valid.toml")], capture_output=True).returncode == 0
    result = subprocess.run([BIN, "simulate", str(path)], capture_output=True, text=True)
    assert result.returncode == 2, result.stderr


def _toml_lines(table, prefix=""):
    """A small TOML writer for the cases above (tables of scalars and arrays)."""
    scalars = {k: v for k, v in table.items() if not isinstance(v, dict)}
    tables = {k: v for k, v in table.items() if isinstance(v, dict)}
    if prefix:
        yield f"[{prefix}]"
    for key, value in scalars.items():
        yield f"{key} = {json.dumps(value)}"
    for key, value in tables.items():
        yield from _toml_lines(value, f"{prefix}.{key}" if prefix else key)
