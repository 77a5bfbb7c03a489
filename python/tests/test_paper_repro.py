"""Tests of the Python module on real geometry (the CGAL test meshes), against the CLI and NumPy.

Run by ctest (python:pytest) with PYTHONPATH=build/python, PR_CLI (the paper_repro program),
PR_CGAL_DATA_DIR (the extracted libcgal-demo data) and PR_SCRATCH (a scratch folder).
"""
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import paper_repro as pr

CLI = os.environ.get("PR_CLI", "paper_repro")
MESHES = pathlib.Path(os.environ.get("PR_CGAL_DATA_DIR", "")) / "data" / "meshes"
SCRATCH = pathlib.Path(os.environ.get("PR_SCRATCH", "/tmp/paper_repro_pytest"))

if not (MESHES / "elk.off").exists():
    pytest.skip(f"CGAL test meshes not found under {MESHES}", allow_module_level=True)


def read_off(path):
    """A plain OFF reader, independent of the library's (Python's float() rounds like strtod)."""
    tokens = []
    for line in open(path):
        tokens += line.split("#")[0].split()
    assert tokens[0] == "OFF"
    nv, nf = int(tokens[1]), int(tokens[2])
    at = 4
    V = np.array([float(t) for t in tokens[at : at + 3 * nv]]).reshape(nv, 3)
    at += 3 * nv
    F = []
    for _ in range(nf):
        n = int(tokens[at])
        assert n == 3
        F.append([int(t) for t in tokens[at + 1 : at + 4]])
        at += 1 + n
    return V, np.array(F, dtype=np.int64)


def write_off(path, V, F):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for v in V:
            out.write(" ".join(repr(float(x)) for x in v) + "\n")
        for f in F:
            out.write("3 " + " ".join(str(int(i)) for i in f) + "\n")


def run_cli(*args, check=True):
    result = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check:
        assert result.returncode == 0, result.stdout + result.stderr
    return result


@pytest.fixture(scope="module")
def scratch():
    shutil.rmtree(SCRATCH, ignore_errors=True)
    SCRATCH.mkdir(parents=True)
    return SCRATCH


def test_dgm_equals_cli_describe_bit_for_bit(scratch):
    mesh = MESHES / "elk.off"
    V, F = read_off(mesh)
    common = ["--quiet", "--cache-dir", scratch / "cache"]
    run_cli("describe", mesh, "--descriptor", "dgm", "--out", scratch / "f32", *common)
    run_cli("describe", mesh, "--descriptor", "dgm", "--float64", "--out", scratch / "f64", *common)
    D = pr.dgm(V, F)
    assert D.shape == (len(V), 24) and D.dtype == np.float64
    assert D.flags["F_CONTIGUOUS"]  # the library's column-major matrix, handed over without a copy
    assert np.isfinite(D).all()
    cli32 = np.load(scratch / "f32" / "elk.dgm.npy")
    cli64 = np.load(scratch / "f64" / "elk.dgm.npy")
    assert cli32.dtype == np.float32 and cli64.dtype == np.float64
    assert np.array_equal(cli32, D.astype(np.float32))
    assert np.array_equal(cli64, D)
    sidecar = json.loads((scratch / "f32" / "elk.dgm.json").read_text())
    assert sidecar["descriptor"]["settings"] == pr.descriptor_settings("dgm")
    assert sidecar["mesh"]["vertices_in_file"] == len(V) and sidecar["mesh"]["removed_vertices"] == []
    # The same settings changed from Python and from --set give the same numbers.
    run_cli("describe", mesh, "--descriptor", "dgm", "--float64", "--set", "heat.system=as_written",
            "--set", "seeds.count=8", "--out", scratch / "set", *common)
    D_set = pr.dgm(V, F, heat={"system": "as_written"}, seeds__count=8)
    assert np.array_equal(np.load(scratch / "set" / "elk.dgm.npy"), D_set)
    assert not np.array_equal(D_set, D)


def test_removed_vertices_get_nan_rows_in_input_order():
    V, F = read_off(MESHES / "elk.off")
    # An unreferenced vertex in front shifts every index by one; validation removes it.
    V_extra = np.vstack([[[5.0, 5.0, 5.0]], V])
    F_extra = F + 1
    H = pr.hks(V, F)
    H_extra = pr.hks(V_extra, F_extra)
    assert H_extra.shape == (len(V) + 1, H.shape[1])
    assert np.isnan(H_extra[0]).all()
    assert np.array_equal(H_extra[1:], H)
    kept = pr.prepare_mesh(V_extra, F_extra)[2]
    assert np.array_equal(kept, np.arange(1, len(V) + 1))


def cotan_laplacian(V, F):
    """Independent cotangent stiffness: L_ij = -(cot a + cot b)/2, L_ii = -sum_j L_ij."""
    n = len(V)
    L = np.zeros((n, n))
    for corner in range(3):
        i, j, k = F[:, corner], F[:, (corner + 1) % 3], F[:, (corner + 2) % 3]
        u, w = V[i] - V[k], V[j] - V[k]  # the angle at k faces edge ij
        cot = np.einsum("ij,ij->i", u, w) / np.linalg.norm(np.cross(u, w), axis=1)
        np.add.at(L, (i, j), -0.5 * cot)
        np.add.at(L, (j, i), -0.5 * cot)
    L[np.diag_indices(n)] = -L.sum(axis=1)
    return L


def test_laplacian_rows_sum_to_zero_and_match_the_cotangent_formula():
    V, F = read_off(MESHES / "pig.off")
    L, M = pr.laplacian(V, F)
    assert L.shape == (len(V), len(V)) and M.shape == L.shape
    scale = abs(L).max()
    assert abs(np.asarray(L.sum(axis=1))).max() < 1e-12 * scale
    assert abs(L - L.T).max() < 1e-14 * scale
    assert abs(L.toarray() - cotan_laplacian(V, F)).max() < 1e-10 * scale
    areas = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    assert M.diagonal().sum() == pytest.approx(areas.sum(), rel=1e-12)
    assert abs(M - M.T).max() == 0 and M.nnz == len(V)  # diagonal
    (data, indices, indptr, shape), mass = pr.laplacian(V, F, scipy=False)
    assert np.array_equal(data, L.data) and np.array_equal(indptr, L.indptr) and shape == L.shape
    assert np.array_equal(mass, M.diagonal())


def test_spectrum_solves_the_generalised_eigenproblem():
    V, F = read_off(MESHES / "pig.off")
    L, M = pr.laplacian(V, F)
    evals, evecs = pr.spectrum(V, F, 12)
    assert evals.shape == (12,) and evecs.shape == (len(V), 12)
    assert np.all(np.diff(evals) >= 0) and abs(evals[0]) < 1e-8
    residual = L @ evecs - (M @ evecs) * evals
    assert abs(residual).max() < 1e-6 * abs(L).max()
    assert abs(evecs.T @ (M @ evecs) - np.eye(12)).max() < 1e-8


def shuffled_copy(V, F, seed):
    perm = np.random.default_rng(seed).permutation(len(V))  # new vertex i = old vertex perm[i]
    inverse = np.empty_like(perm)
    inverse[perm] = np.arange(len(V))
    return V[perm], inverse[F], perm


def test_match_of_a_shuffled_mesh_recovers_the_permutation(scratch):
    mesh = MESHES / "elk.off"
    V, F = read_off(mesh)
    V2, F2, perm = shuffled_copy(V, F, 7)
    shuffled = scratch / "elk_shuffled.off"
    write_off(shuffled, V2, F2)
    gt = scratch / "elk_gt.txt"
    gt.write_text("".join(f"{p}\n" for p in perm))
    out = scratch / "elk_map.txt"
    result = run_cli("match", mesh, shuffled, "--gt", gt, "--zoomout", "20:40", "--out", out, "--quiet",
                     "--cache-dir", scratch / "cache")
    cli_map = np.loadtxt(out, dtype=np.int64)
    # target vertex t is source vertex perm[t]
    assert np.mean(cli_map == perm) > 0.99, np.mean(cli_map == perm)
    record = json.loads(out.with_suffix(".json").read_text())
    assert record["evaluation"]["hit_at_10_percent"] > 0.99
    assert record["evaluation"]["mean_geodesic_error"] < 0.01
    assert "hit@10%" in result.stdout
    # The module runs the same pipeline (uncached): the same map.
    py = pr.match(V, F, V2, F2, k=20, zoomout=40, ground_truth=perm.tolist())
    assert np.array_equal(py["target_to_source"], cli_map)
    assert py["quality"]["hit_at_10_percent"] == record["evaluation"]["hit_at_10_percent"]


def test_functional_map_and_zoomout_on_arrays():
    V, F = read_off(MESHES / "elk.off")
    V2, F2, perm = shuffled_copy(V, F, 3)
    shapes = []
    for v, f in ((V, F), (V2, F2)):
        Vn, Fn, _ = pr.prepare_mesh(v, f)
        evals, evecs = pr.spectrum(Vn, Fn, 40)
        shapes.append((evals, evecs, pr.mass(Vn, Fn), pr.wks(Vn, Fn, prepare=False)))
    C, summary = pr.functional_map(*shapes[0], *shapes[1], k=20, summary=True)
    assert C.shape == (20, 20) and summary["iterations"] > 0
    p2p = pr.point_map(C, shapes[0][1], shapes[1][1])
    C40, refined = pr.zoomout(C, shapes[0][1], shapes[1][1], shapes[1][2], k_final=40)
    assert C40.shape == (40, 40) and refined.shape == (len(V),)
    assert np.mean(refined == perm) > 0.99
    assert np.mean(refined == perm) >= np.mean(p2p == perm)
    with pytest.raises(pr.ConfigError, match="w_orient"):
        pr.functional_map(*shapes[0], *shapes[1], w_orient=1.0)


def test_vlad_and_retrieval_scores():
    rng = np.random.default_rng(0)
    # Two classes of "shapes": per-vertex features around different centres.
    shapes = [rng.normal(loc=3.0 * (i % 2), size=(200, 4)) for i in range(8)]
    labels = ["a" if i % 2 == 0 else "b" for i in range(8)]
    encoder = pr.vlad_fit(shapes, clusters=4, seed=13)
    codes = pr.vlad_encode(encoder, shapes)
    assert codes.shape == (8, 16) and encoder.centroids.shape == (4, 4)
    assert np.allclose(np.linalg.norm(codes, axis=1), 1.0)  # VLAD ends with global L2
    assert np.array_equal(encoder.encode(shapes), codes)
    scores = pr.retrieval_scores(codes, labels)
    # Leave-one-out mAP by hand, from the same cosine distances.
    X = codes / np.linalg.norm(codes, axis=1, keepdims=True)
    D = 1.0 - X @ X.T
    aps = []
    for q in range(8):
        order = [j for j in np.argsort(D[q], kind="stable") if j != q]
        hits = np.array([labels[j] == labels[q] for j in order])
        precision = np.cumsum(hits) / np.arange(1, len(order) + 1)
        aps.append((precision * hits).sum() / hits.sum())
    assert scores["map"] == pytest.approx(np.mean(aps), abs=1e-12)
    assert pr.retrieval_scores(None, labels, distances=D)["map"] == pytest.approx(scores["map"], abs=1e-12)
    # Classes are grouped by Python equality, as a dict's keys: 1, 1.0 and numpy.int64(1) are one class.
    ints = [i % 2 for i in range(8)]
    mixed = [float(c) if i < 3 else np.int64(c) if i < 6 else c for i, c in enumerate(ints)]
    assert pr.retrieval_scores(codes, mixed) == pr.retrieval_scores(codes, ints) == scores
    with pytest.raises(pr.ConfigError, match="clustres"):
        pr.vlad_fit(shapes, clustres=4)


def test_errors_are_python_exceptions_with_the_library_messages(scratch):
    V, F = read_off(MESHES / "pig.off")
    bad = V.copy()
    bad[3, 1] = np.nan
    with pytest.raises(pr.MeshError, match="non-finite"):
        pr.dgm(bad, F)
    with pytest.raises(pr.InvalidInputError):  # the base class catches every input error
        pr.dgm(bad, F)
    with pytest.raises(ValueError):
        pr.dgm(bad, F)
    with pytest.raises(pr.ConfigError) as python_error:
        pr.dgm(V, F, seeds={"cuont": 3})
    cli = run_cli("describe", MESHES / "pig.off", "--set", "seeds.cuont=3", "--out", scratch / "bad",
                  "--cache-dir", scratch / "cache", check=False)
    assert cli.returncode == 2
    message = str(python_error.value)
    reason = message[message.index("key 'seeds.cuont'"):]
    assert reason in cli.stderr, (message, cli.stderr)
    assert "count" in reason  # the suggestion
    with pytest.raises(pr.ConfigError, match="unknown descriptor 'dmg'"):
        pr.descriptor(V, F, "dmg")
