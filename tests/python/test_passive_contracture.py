"""`gaitnet-passive-contracture`: the passive force a contracture costs over a
walk (here the reference gait played back for 2 s) grows as the muscle
shortens, from almost none on the healthy muscle to the passive curve's cap
(`passive_cap_beyond` 1.5 l_opt of the shipped model: 0.504 f_max)."""

import json
import subprocess
from pathlib import Path

import pytest

from gaitnet_train import passive_contracture
from test_opensim_export import gaitnet_binary

# The De Groote passive curve of the shipped model at its cap, 1.5 l_opt, / f_max.
PASSIVE_AT_CAP = 0.504
CAP_TOLERANCE = 0.005  # the tendon's stretch at that force moves the fibre a little below the cap


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    out = tmp_path_factory.mktemp("passive") / "run"
    subprocess.run([gaitnet_binary(), "simulate", "--playback", "--seconds", "2", "--out", str(out)], check=True)
    return out


def test_passive_force_grows_with_contracture_up_to_the_cap(walk):
    n_poses, rows = passive_contracture.table(walk, ["soleus", "psoas"], every=4)
    frames = len((walk / "trajectory.csv").read_text().splitlines()) - 1
    assert n_poses == -(-frames // 4)
    for muscle, units, worst in rows:
        assert units > 0
        assert worst[0] < 0.1, f"{muscle}: a healthy muscle is nearly slack in a healthy walk ({worst[0]:.3f})"
        assert all(b >= a - 1e-12 for a, b in zip(worst, worst[1:])), f"{muscle}: {worst}"
        assert max(worst) <= PASSIVE_AT_CAP + CAP_TOLERANCE, f"{muscle}: {worst}"


def test_unknown_muscles_and_folders_are_named(walk, tmp_path):
    with pytest.raises(SystemExit, match="L_biceps_brachialis"):
        passive_contracture.table(walk, ["biceps_brachialis"], every=1)
    with pytest.raises(SystemExit, match="trajectory.csv"):
        passive_contracture.table(tmp_path, ["soleus"], every=1)


def test_a_candidate_model_with_a_higher_cap_is_measured_beyond_the_shipped_cap(walk, tmp_path):
    """`--model` measures another model file: with the cap at 2.0 l_opt a soleus contracture of 0.65
    pulls past the shipped cap, and the healthy muscle reads as on the shipped model."""
    doc = json.loads((Path(__file__).parents[2] / "assets" / "model.json").read_text())
    doc["physiological_law"]["passive_cap_beyond"] = 2.0
    candidate = tmp_path / "model_cap2.json"
    candidate.write_text(json.dumps(doc))
    _, shipped = passive_contracture.table(walk, ["soleus"], every=4)
    _, raised = passive_contracture.table(walk, ["soleus"], every=4, model_file=str(candidate))
    assert raised[0][2][0] == pytest.approx(shipped[0][2][0], abs=1e-9)
    assert raised[0][2][-1] > 2 * PASSIVE_AT_CAP, raised
