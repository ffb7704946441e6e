"""Layout design from Python (issue 36): design_layout gives what `dockbench
layout design` writes to design.json, the problem pickles, and on a Dask
cluster of two local workers the result is the same as in one process."""
import json
import os
import pickle
import subprocess

import pytest

import dockbench

FIXTURES = os.environ.get("DOCKBENCH_FIXTURES_DIR", "fixtures")

SPEC = """name: small
camera: {fixtures}/cameras/pinhole_1280x960_f1000.yaml
envelope: env.yaml
start_layout: {fixtures}/layouts/paper_ring8.yaml
lights: {{min: 7, max: 8}}
placement: {{radius_mm: {{min: 400, max: 600}}, max_height_mm: 100}}
min_spacing_mm: 150
search: {{seed: 8, starts: 3, iterations: 5, finalists: 2, finalist_trials: 15}}
"""


@pytest.fixture()
def spec(tmp_path):
    (tmp_path / "env.yaml").write_text(
        "distances_m: [3, 6]\nbearings_deg: [0, 20]\ntrials_per_cell: 20\n")
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.format(fixtures=os.path.abspath(FIXTURES)))
    return path


def test_design_layout_is_the_command_lines_design_json(spec, tmp_path):
    result = dockbench.design_layout(spec)
    best = result.pop("best_layout")
    assert len(best.ids) in (7, 8)
    assert result["ranked"][0]["score"]["feasible"]
    assert result["start"]["score"]["symmetry_margin_sigma"] < 1e-9
    out = tmp_path / "out"
    subprocess.run([os.environ.get("DOCKBENCH_CLI", "dockbench"), "layout", "design",
                    str(spec), "-o", str(out), "--quiet", "--no-plots"], check=True,
                   capture_output=True)
    written = json.loads((out / "design.json").read_text())
    # The file names the spec as given on the command line; the rest is equal.
    for d in (written, result):
        d.pop("spec")
    assert written == result


def test_a_bad_spec_is_a_value_error_naming_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera: c.yaml\nenvelope: e.yaml\nlights: 8\n")
    with pytest.raises(ValueError, match="bad.yaml: placement: missing"):
        dockbench.design_layout(bad)


def test_the_problem_pickles_and_one_start_is_pure(spec):
    problem = dockbench.LayoutDesignProblem.read(spec)
    again = pickle.loads(pickle.dumps(problem))
    assert again.starts == problem.starts == [(7, 0), (7, 1), (7, 2), (8, 0), (8, 1), (8, 2)]
    assert dockbench.design_start(again, 8, 1) == dockbench.design_start(problem, 8, 1)


def test_a_dask_cluster_gives_the_single_process_result(spec):
    distributed = pytest.importorskip("dask.distributed")
    local = dockbench.design_layout(spec, threads=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = dockbench.design_layout(spec, client=client)
    assert remote.pop("best_layout").ids == local.pop("best_layout").ids
    assert remote == local
