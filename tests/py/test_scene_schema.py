"""api/scene.schema.json: a valid draft 2020-12 schema that accepts every example scene and refuses
bad ones, and the solver's `mitralsph check` agrees with it on the same scenes."""
import json
import os
import pathlib
import subprocess

import jsonschema
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("MITRALSPH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("MITRALSPH_BUILD_DIR", SOURCE_DIR / "build"))
SCHEMA_PATH = SOURCE_DIR / "api" / "scene.schema.json"
EXAMPLES = sorted((SOURCE_DIR / "api" / "examples").glob("*.json"))
CLI = BUILD_DIR / "solver" / "mitralsph"

LEAFLET = {"type": "rectangle", "min": [0.01, 0.0], "max": [0.0105, 0.019]}
POST = {"type": "circle", "center": [0.05, 0.01], "radius": 0.002}

# (name, scene patch, the JSON pointer the solver reports)
BAD_SCENES = [
    ("unknown_field", {"colour": "red"}, "/colour"),
    ("negative_density", {"fluid": {"density": -1}}, "/fluid/density"),
    ("viscosity_string", {"fluid": {"viscosity": "water"}}, "/fluid/viscosity"),
    ("cfl_above_one", {"time": {"cfl": 1.5}}, "/time/cfl"),
    ("end_zero", {"time": {"end": 0}}, "/time/end"),
    ("dx_zero", {"resolution": {"dx": 0}}, "/resolution/dx"),
    ("scheme_as_integer", {"method": {"scheme": 4}}, "/method/scheme"),
    ("unknown_kernel", {"method": {"kernel": "gaussian"}}, "/method/kernel"),
    ("xsph_one", {"method": {"xsph_epsilon": 1}}, "/method/xsph_epsilon"),
    ("no_penetration_as_number", {"method": {"no_penetration": 0}}, "/method/no_penetration"),
    ("body_force_scalar", {"body_force": {"amplitude": 9.81}}, "/body_force/amplitude"),
    ("sine_period_zero", {"domain": {"left": {"velocity": {"period": 0}}}}, "/domain/left/velocity/period"),
    ("side_type_unknown", {"domain": {"top": {"type": "door"}}}, "/domain/top/type"),
    ("wall_with_pressure", {"domain": {"bottom": {"pressure": 0}}}, "/domain/bottom/pressure"),
    ("retyped_side_foreign_member", {"domain": {"left": {"type": "wall", "profile": "uniform"}}},
     "/domain/left/profile"),
    ("inlet_without_velocity", {"domain": {"right": {"type": "inlet"}}}, "/domain/right/velocity"),
    ("periodic_alone", {"domain": {"left": {"type": "periodic"}}}, "/domain/left/type"),
    ("body_name_with_slash",
     {"bodies": [{"name": "a/b", "kind": "wall", "shape": POST}]}, "/bodies/0/name"),
    ("body_name_dot_dot", {"bodies": [{"name": "..", "kind": "wall", "shape": POST}]}, "/bodies/0/name"),
    ("body_without_shape", {"bodies": [{"name": "a", "kind": "wall"}]}, "/bodies/0/shape"),
    ("polygon_two_points",
     {"bodies": [{"name": "a", "kind": "wall",
                  "shape": {"type": "polygon", "points": [[0.05, 0.0], [0.06, 0.01]]}}]},
     "/bodies/0/shape/points"),
    ("negative_radius",
     {"bodies": [{"name": "a", "kind": "wall", "shape": dict(POST, radius=-0.002)}]},
     "/bodies/0/shape/radius"),
    ("clamp_on_wall_body",
     {"bodies": [{"name": "a", "kind": "wall", "shape": POST, "clamp": POST}]}, "/bodies/0/clamp"),
    ("poisson_above_half",
     {"bodies": [{"name": "l", "kind": "elastic", "shape": LEAFLET,
                  "material": {"poisson_ratio": 0.6}}]}, "/bodies/0/material/poisson_ratio"),
    ("damping_negative", {"method": {"damping": -1}}, "/method/damping"),
    ("probe_name_with_slash",
     {"probes": [{"name": "a/b", "type": "point", "at": [0.0, 0.01]}]}, "/probes/0/name"),
    ("probe_type_unknown",
     {"probes": [{"name": "p", "type": "line", "at": [0.0, 0.01]}]}, "/probes/0/type"),
    ("section_without_end",
     {"probes": [{"name": "s", "type": "section", "from": [0.0, 0.0]}]}, "/probes/0/to"),
    ("formulation_unknown",
     {"bodies": [{"name": "l", "kind": "elastic", "shape": LEAFLET,
                  "material": {"formulation": "eulerian"}}]}, "/bodies/0/material/formulation"),
    ("material_unknown_member",
     {"bodies": [{"name": "l", "kind": "elastic", "shape": LEAFLET,
                  "material": {"youngs_modulus": 3.6e6}}]}, "/bodies/0/material/youngs_modulus"),
]

GOOD_SCENES = [
    ("empty", {}),
    ("no_leaflet", {"bodies": []}),
    ("left_wall", {"domain": {"left": {"type": "wall"}}}),
    ("reset_waveform_to_default", {"domain": {"left": {"velocity": {"waveform": None}}}}),
    ("solid_only", {"fluid": None, "domain": {"left": {"type": "wall"}, "right": {"type": "symmetry"}}}),
    ("fine_leaflet", {"bodies": [{"name": "leaflet", "kind": "elastic", "shape": LEAFLET, "dx": 1.25e-4,
                                  "material": {"shear_modulus": 1e6}}]}),
    ("total_lagrangian_plate", {"fluid": None, "domain": {"left": {"type": "wall"}, "right": {"type": "symmetry"}},
                                "bodies": [{"name": "l", "kind": "elastic", "shape": LEAFLET,
                                            "material": {"poisson_ratio": 0.45, "formulation": "total_lagrangian"}}]}),
    ("gravity_ramp", {"body_force": {"amplitude": [0, -9.81], "waveform": "ramp", "period": 0.1}}),
]


@pytest.fixture(scope="module")
def schema():
    with open(SCHEMA_PATH) as f:
        return json.load(f)


@pytest.fixture(scope="module")
def validator(schema):
    return jsonschema.Draft202012Validator(schema)


def test_schema_is_valid_draft_2020_12(schema):
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)


def _subschemas(node, path="#"):
    if isinstance(node, dict):
        yield path, node
        for key, value in node.items():
            yield from _subschemas(value, f"{path}/{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _subschemas(value, f"{path}/{i}")


def test_every_object_refuses_unknown_members(schema):
    objects = [(p, s) for p, s in _subschemas(schema) if s.get("type") == "object"]
    assert len(objects) >= 10
    for path, s in objects:
        assert s.get("additionalProperties") is False, path


def test_every_field_has_a_description(schema):
    """Every field a user can write is described (with its unit); the conditions of if/then and
    the per-type member lists of a side only restate fields described elsewhere."""
    checked = 0
    for path, s in _subschemas(schema):
        props = s.get("properties")
        if not isinstance(props, dict) or "/if" in path or "/then" in path or path.endswith("Side"):
            continue
        for name, prop in props.items():
            if prop is False or "const" in prop:
                continue
            assert prop.get("description"), f"{path}/properties/{name}"
            checked += 1
    assert checked >= 40


def test_top_level_fields_are_optional(validator, schema):
    assert "required" not in schema
    assert validator.is_valid({})


def test_default_example_is_the_full_default_scene():
    default = json.loads((SOURCE_DIR / "api" / "examples" / "default.json").read_text())
    assert set(default) == {"fluid", "body_force", "domain", "bodies", "resolution", "time", "method",
                            "probes"}
    assert [p["name"] for p in default["probes"]] == ["upstream", "downstream", "inlet", "mid_channel"]
    assert default["bodies"][0]["name"] == "leaflet"


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_examples_validate(validator, path):
    errors = [e.message for e in validator.iter_errors(json.loads(path.read_text()))]
    assert not errors


@pytest.mark.parametrize("name,scene", GOOD_SCENES, ids=[c[0] for c in GOOD_SCENES])
def test_schema_accepts_good_scenes(validator, name, scene):
    errors = [e.message for e in validator.iter_errors(scene)]
    assert not errors


@pytest.mark.parametrize("name,scene,pointer", BAD_SCENES, ids=[c[0] for c in BAD_SCENES])
def test_schema_refuses_bad_scenes(validator, name, scene, pointer):
    assert not validator.is_valid(scene), f"schema accepted {scene}"


def _check(scene, tmp_path):
    if not CLI.exists():
        pytest.fail(f"{CLI} is not built")
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    return subprocess.run([str(CLI), "check", str(path)], capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_cli_accepts_examples(path, tmp_path):
    result = _check(json.loads(path.read_text()), tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("name,scene", GOOD_SCENES, ids=[c[0] for c in GOOD_SCENES])
def test_cli_accepts_good_scenes(name, scene, tmp_path):
    result = _check(scene, tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("name,scene,pointer", BAD_SCENES, ids=[c[0] for c in BAD_SCENES])
def test_cli_refuses_bad_scenes_naming_the_pointer(name, scene, pointer, tmp_path):
    result = _check(scene, tmp_path)
    output = result.stdout + result.stderr
    assert result.returncode != 0, output
    assert pointer in output, output
