"""The result file matches api/hdf5-layout.md, read with h5py as a user would.

The C++ unit test ResultWriter.WritesSampleFile writes sample.h5 and sample.xmf into
$MITRALSPH_SAMPLE_DIR; this test runs it and checks every group, dataset, dtype, shape, units
attribute and the XDMF sidecar's references.
"""

import json
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

h5py = pytest.importorskip("h5py")

UNITS = {
    "position": "m",
    "velocity": "m/s",
    "pressure": "Pa",
    "density": "kg/m^3",
    "kind": "1",
    "id": "1",
    "stress": "Pa",
}


def attr_str(value):
    return value.decode() if isinstance(value, bytes) else str(value)


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    # ctest sets MITRALSPH_BUILD_DIR; by hand the README's build folder is the default.
    build = os.environ.get("MITRALSPH_BUILD_DIR") or str(Path(__file__).resolve().parents[2] / "build")
    binary = Path(build) / "tests" / "mitralsph_unit_tests"
    if not binary.exists():
        pytest.fail(f"{binary} is not built")
    out = tmp_path_factory.mktemp("sample")
    env = dict(os.environ, MITRALSPH_SAMPLE_DIR=str(out))
    subprocess.run([str(binary), "--gtest_filter=ResultWriter.WritesSampleFile"], env=env,
                   check=True, capture_output=True, timeout=120)
    return out / "sample.h5"


def test_root_attributes_and_scene(sample):
    with h5py.File(sample, "r") as f:
        assert int(f.attrs["format_version"]) == 1
        kinds = json.loads(attr_str(f.attrs["kinds"]))
        assert kinds == {"fluid": 0, "wall": 1, "elastic": 2, "inlet_buffer": 3,
                         "outlet_buffer": 4}
        assert int(f["snapshots"].attrs["frames_complete"]) == 3
        scene = f["scene"]
        assert scene.shape == ()
        assert h5py.check_string_dtype(scene.dtype).encoding == "utf-8"
        parsed = json.loads(scene[()].decode("utf-8"))
        assert parsed["name"] == "sample"
        assert parsed["note"] == "unicode: \u00b5m, \u03c1"


def test_snapshots(sample):
    with h5py.File(sample, "r") as f:
        names = sorted(f["snapshots"])
        assert names == ["000000", "000001", "000002"]
        for index, name in enumerate(names):
            g = f["snapshots"][name]
            n = 50 + index
            assert g.attrs["time"].dtype == np.float64
            assert g.attrs["step"].dtype == np.int64
            assert float(g.attrs["time"]) == pytest.approx(0.01 * index)
            assert int(g.attrs["step"]) == 10 * index
            assert int(g.attrs["index"]) == index
            assert int(g.attrs["generation"]) == 0
            expected = {
                "position": ((n, 2), np.float64),
                "velocity": ((n, 2), np.float64),
                "pressure": ((n,), np.float64),
                "density": ((n,), np.float64),
                "kind": ((n,), np.int32),
                "id": ((n,), np.int64),
            }
            if index == 1:
                expected["stress"] = ((n, 4), np.float64)
            assert set(g) == set(expected)
            for ds, (shape, dtype) in expected.items():
                assert g[ds].shape == shape, (name, ds)
                assert g[ds].dtype == dtype, (name, ds)
                assert attr_str(g[ds].attrs["units"]) == UNITS[ds], (name, ds)
            pos = g["position"][()]
            assert pos[3, 0] == pytest.approx(3e-3 + 1e-7 * index)
            assert list(g["id"][:3]) == [1000000 * index + i for i in range(3)]


def test_bodies(sample):
    with h5py.File(sample, "r") as f:
        body = f["bodies"]["leaflet"]
        assert body["time"].shape == (12,)
        assert body["force"].shape == (12, 2)
        assert body["time"].maxshape == (None,)
        assert body["force"].maxshape == (None, 2)
        assert body["time"].chunks is not None
        assert attr_str(body["time"].attrs["units"]) == "s"
        assert attr_str(body["force"].attrs["units"]) == "N/m"
        assert np.all(np.diff(body["time"][()]) > 0)


def test_elastic_body_series(sample):
    # An elastic body: tip (T x 2), max_von_mises (T) and energy (T x 2, kinetic and elastic,
    # named by a columns attribute) beside time and force, all extendible.
    with h5py.File(sample, "r") as f:
        body = f["bodies"]["plate"]
        assert set(body) == {"time", "force", "tip", "max_von_mises", "energy"}
        expected = {"time": ((3,), "s"), "force": ((3, 2), "N/m"), "tip": ((3, 2), "m"),
                    "max_von_mises": ((3,), "Pa"), "energy": ((3, 2), "J/m")}
        for name, (shape, units) in expected.items():
            ds = body[name]
            assert ds.shape == shape, name
            assert ds.dtype == np.float64, name
            assert ds.maxshape[0] is None, name
            assert attr_str(ds.attrs["units"]) == units, name
        assert json.loads(attr_str(body["energy"].attrs["columns"])) == ["kinetic", "elastic"]
        assert body["tip"][2, 1] == pytest.approx(0.098)
        assert list(body["max_von_mises"][()]) == pytest.approx([0.0, 1e3, 2e3])
        assert list(body["energy"][2]) == pytest.approx([1.0, 0.5])
        # A wall body (or one without elastic particles) keeps time and force only.
        assert set(f["bodies"]["leaflet"]) == {"time", "force"}


def test_probes(sample):
    with h5py.File(sample, "r") as f:
        probes = f["probes"]
        assert set(probes) == {"upstream", "inlet"}
        point, section = probes["upstream"], probes["inlet"]
        assert set(point) == {"time", "pressure", "velocity"}
        assert set(section) == {"time", "flow_rate"}
        assert point["pressure"].shape == (3,) and point["velocity"].shape == (3, 2)
        assert section["flow_rate"].shape == (3,)
        units = {"time": "s", "pressure": "Pa", "velocity": "m/s", "flow_rate": "m^2/s"}
        for g in (point, section):
            for name, ds in g.items():
                assert ds.dtype == np.float64
                assert attr_str(ds.attrs["units"]) == units[name]
        assert list(point["pressure"][()]) == pytest.approx([100.0, 101.0, 102.0])
        assert list(section["flow_rate"][()]) == pytest.approx([0.0, 2e-3, 4e-3])
        assert list(point["time"][()]) == list(section["time"][()])


def test_diagnosis(sample):
    with h5py.File(sample, "r") as f:
        d = f["diagnosis"]
        assert attr_str(d.attrs["reason"]) == "velocity_blowup"
        assert int(d.attrs["step"]) == 420
        assert float(d.attrs["time"]) == pytest.approx(0.042)
        for key in ("limit", "message"):
            assert attr_str(d.attrs[key])
        j = json.loads(attr_str(d.attrs["json"]))
        assert j["reason"] == "velocity_blowup" and len(j["particles"]) == 2
        assert list(d["id"][()]) == [7, 8]
        assert d["position"].shape == (2, 2)
        assert d["velocity"].shape == (2, 2)
        for ds in ("kind", "pressure", "density", "value"):
            assert d[ds].shape == (2,)
        assert attr_str(d["value"].attrs["units"]) == "m/s"
        assert j["particles"][0]["value"] == pytest.approx(d["value"][0])


def test_xdmf_sidecar(sample):
    xmf = sample.with_suffix(".xmf")
    root = ET.parse(xmf).getroot()
    assert root.tag == "Xdmf"
    collection = root.find("Domain/Grid")
    assert collection.get("GridType") == "Collection"
    assert collection.get("CollectionType") == "Temporal"
    grids = collection.findall("Grid")
    assert len(grids) == 3
    with h5py.File(sample, "r") as f:
        for index, grid in enumerate(grids):
            assert float(grid.find("Time").get("Value")) == pytest.approx(0.01 * index)
            topo = grid.find("Topology")
            assert topo.get("TopologyType") == "Polyvertex"
            n = int(topo.get("NumberOfElements"))
            assert n == 50 + index
            assert grid.find("Geometry").get("GeometryType") == "XY"
            names = {a.get("Name") for a in grid.findall("Attribute")}
            expected = {"velocity", "pressure", "density", "kind", "id"}
            assert names == (expected | {"stress"} if index == 1 else expected)
            for item in grid.iter("DataItem"):
                assert item.get("Format") == "HDF"
                file_name, dataset = item.text.strip().split(":", 1)
                assert file_name == sample.name, "the sidecar names the .h5 by file name only"
                assert dataset in f, dataset
                dims = tuple(int(x) for x in item.get("Dimensions").split())
                assert dims == f[dataset].shape, dataset
