"""The polyfab Python module: the README's example, numpy in and out, errors, threads."""
import json
import os
import subprocess

import numpy as np
import pytest

import polyfab

CLI = os.environ.get("POLYFAB_CLI", "polyfab")


@pytest.fixture(scope="module")
def good_u(tmp_path_factory):
    folder = tmp_path_factory.mktemp("u")
    subprocess.run([CLI, "example", "u", "-o", str(folder), "-q"], check=True)
    return str(folder / "u_model.obj"), str(folder / "u_polycube.obj")


def test_the_readme_example(good_u, tmp_path):
    m, p = good_u
    r = polyfab.decompose(m, p, cuts="minimal", resolution=128, threads=2)
    assert r.counts["pieces"] == len(r.pieces)
    assert r.counts["pieces"] == r.counts["surface"] + r.counts["internal"]
    assert r.counts["pieces"] < 5  # minimal cuts fewer pieces than the paper's 5
    piece = r.pieces[0]
    v, t = piece.vertices, piece.triangles
    assert v.dtype == np.float64 and v.ndim == 2 and v.shape[1] == 3
    assert t.dtype == np.int32 and t.shape[1] == 3
    assert t.min() >= 0 and t.max() < len(v)
    assert piece.tags.shape == (len(t),)
    r.write(str(tmp_path / "out"), format="stl")
    files = sorted(os.listdir(tmp_path / "out"))
    assert "report.json" in files and "piece_000.stl" in files
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["counts"]["pieces"] == r.counts["pieces"]
    assert report["parameters"]["cuts"] == "minimal"


def test_paper_mode_gives_five_closed_pieces_whose_volumes_add_up(good_u):
    r = polyfab.decompose(*good_u)
    assert r.counts == {"pieces": 5, "surface": 5, "internal": 0}
    total = 0.0
    for piece in r.pieces:
        assert piece.is_ball, piece.check
        v, t = piece.vertices, piece.triangles
        # Signed volume of the piece's own triangle mesh equals the reported volume.
        own = np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
        assert own == pytest.approx(piece.volume, rel=1e-9)
        total += piece.volume
    model_volume = json.loads(r.report())["totals"]["model_volume"]
    assert total == pytest.approx(model_volume, rel=1e-2)


def test_arrays_in_give_the_same_pieces_as_files(good_u):
    m, p = good_u

    def read_obj(path):
        vs, fs = [], []
        for line in open(path):
            parts = line.split()
            if parts and parts[0] == "v":
                vs.append([float(x) for x in parts[1:4]])
            elif parts and parts[0] == "f":
                fs.append([int(x.split("/")[0]) - 1 for x in parts[1:]])
        return np.array(vs), np.array(fs)

    mv, faces = read_obj(m)
    pv, faces2 = read_obj(p)
    assert (faces == faces2).all()
    a = polyfab.decompose_arrays(mv, pv, faces, threads=1)
    b = polyfab.decompose(m, p, threads=2)
    assert a.counts == b.counts
    for pa, pb in zip(a.pieces, b.pieces):
        assert (pa.triangles == pb.triangles).all()
        assert np.array_equal(pa.vertices, pb.vertices)


def test_errors_are_polyfab_exceptions(good_u, tmp_path):
    m, p = good_u
    with pytest.raises(polyfab.InputError, match="cut mode"):
        polyfab.decompose(m, p, cuts="everything")
    with pytest.raises(polyfab.Error):
        polyfab.decompose(str(tmp_path / "missing.obj"), p)
    with pytest.raises(polyfab.InputError, match="shape"):
        polyfab.decompose_arrays(np.zeros((4, 2)), np.zeros((4, 3)), np.zeros((1, 3), dtype=int))
    with pytest.raises(polyfab.InputError, match="exactly one"):
        polyfab.decompose_arrays(np.zeros((4, 3)), np.zeros((4, 3)))
    assert issubclass(polyfab.InputError, polyfab.Error)


def test_until_cuboids_has_counts_but_no_pieces(good_u):
    r = polyfab.decompose(*good_u, until="cuboids")
    assert r.counts["pieces"] == 5
    assert r.pieces == []


@pytest.fixture(scope="module")
def torus(tmp_path_factory):
    folder = tmp_path_factory.mktemp("torus")
    subprocess.run([CLI, "example", "torus", "-o", str(folder), "-q"], check=True)
    return str(folder / "torus.obj")


def read_obj(path):
    vertices, triangles = [], []
    for line in open(path):
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            triangles.append([int(x.split("/")[0]) - 1 for x in line.split()[1:4]])
    return np.array(vertices), np.array(triangles)


def test_a_bare_mesh_gives_closed_flat_cut_pieces_whose_volumes_add_up(torus):
    r = polyfab.decompose_mesh(torus, cells=10, cuts="minimal")
    assert len(r.pieces) == r.counts["pieces"] > 1
    assert all(p.is_ball for p in r.pieces)
    report = json.loads(r.report())
    assert report["input_kind"] == "bare mesh"
    assert report["voxel_polycube"]["cells"][0] <= 10
    assert abs(report["totals"]["volume_error"]) < 1e-9
    # Every interface triangle lies on one lattice plane, to 1e-9 of a cell.
    frame = report["voxel_polycube"]
    rotation, origin = np.array(frame["rotation"]), np.array(frame["origin"])
    for p in r.pieces:
        lattice = (p.vertices @ rotation.T - origin) / frame["cell_size"]
        corners = lattice[p.triangles[p.tags == 1]]  # (k, 3 corners, 3 axes)
        near = np.abs(corners - np.round(corners)) < 1e-9
        same = np.abs(corners - corners[:, :1, :]) < 1e-9
        assert np.all(np.any(np.all(near & same, axis=1), axis=1))


def test_bare_arrays_in_give_the_same_pieces_as_the_file(torus):
    v, t = read_obj(torus)
    a = polyfab.decompose_mesh_arrays(v, t, cells=8, threads=1)
    b = polyfab.decompose_mesh(torus, cells=8, threads=2)
    assert len(a.pieces) == len(b.pieces)
    for p, q in zip(a.pieces, b.pieces):
        assert np.array_equal(p.triangles, q.triangles)
        assert np.allclose(p.vertices, q.vertices, rtol=0, atol=1e-12)


def test_bare_mesh_errors_are_polyfab_exceptions(torus):
    v, t = read_obj(torus)
    with pytest.raises(polyfab.InputError, match="open"):
        polyfab.decompose_mesh_arrays(v, t[1:])  # a hole
    with pytest.raises(polyfab.InputError, match="vertex"):
        polyfab.decompose_mesh_arrays(v, t + len(v))
    with pytest.raises(polyfab.InputError, match="uses vertex"):
        polyfab.decompose_mesh_arrays(v, t + len(v), repair=True)
    with pytest.raises(polyfab.InputError, match="cell_size"):
        polyfab.decompose_mesh(torus, cell_sizes=2.0)


def test_print_plan_keywords(good_u, tmp_path):
    m, p = good_u
    r = polyfab.decompose(m, p, printer="180x180x180", model_size=300, merge="free")
    plan = r.plan
    assert plan is not None
    assert plan["pieces_before"] == r.counts["pieces"]
    assert plan["lower_bound"] <= plan["pieces_after"] <= plan["pieces_before"]
    assert plan["unfitting"] == []
    report = json.loads(r.report(timings=False))
    assert report["print"]["pieces_after"] == plan["pieces_after"]
    r.write(str(tmp_path / "out"), format="3mf", orient=True)
    files = os.listdir(tmp_path / "out" / "print")
    assert "plate_01.3mf" in files and "piece_000.3mf" in files
    assert polyfab.decompose(m, p).plan is None  # no printer, no plan
    with pytest.raises(polyfab.InputError, match="printer"):
        polyfab.decompose(m, p, printer="prusa")
    with pytest.raises(polyfab.InputError, match="merge"):
        polyfab.decompose(m, p, printer="prusa-mk4", merge="glue")
    with pytest.raises(polyfab.InputError, match="until"):
        polyfab.decompose(m, p, printer="prusa-mk4", until="cuboids")


SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data")


def test_cut_pieces_that_do_not_close_are_merged_unless_kept_open():
    m = os.path.join(SHARED, "huang2014", "kitty", "orig.obj")
    p = os.path.join(SHARED, "huang2014", "kitty", "polycube.obj")
    if not (os.path.exists(m) and os.path.exists(p)):
        pytest.skip("../shared/data/huang2014/kitty is absent; skipped")
    cut = polyfab.decompose(m, p, skin="exact", keep_open=True)
    merged = polyfab.decompose(m, p, skin="exact")
    assert len(cut.pieces) == cut.counts["pieces"]
    assert all(piece.is_ball for piece in merged.pieces), [x.check for x in merged.pieces]
    report = json.loads(merged.report())
    assert report["parameters"]["keep_open"] is False
    assert json.loads(cut.report())["parameters"]["keep_open"] is True
    gone = report["totals"]["exact"]["merged_pieces"]
    assert len(merged.pieces) + gone == len(cut.pieces)
    # Every cuboid in exactly one piece.
    assert sorted(c for x in merged.pieces for c in x.cuboids) == list(range(cut.counts["pieces"]))
    if all(piece.is_ball for piece in cut.pieces):  # the cuts have learnt to close kitty
        assert gone == 0
        return
    assert gone > 0
    assert any("merged with the pieces they meet there" in w for w in merged.warnings)
    assert not any("merged with the pieces" in w for w in cut.warnings)
