"""`gaitnet-evaluate-presets`' published criteria read the report's signatures as the issue of
each preset states them; here Trendelenburg's, whose drop and lean sides matter."""

from gaitnet_train.evaluate_presets import CRITERIA


def run(obliquity_range, single_stance_obliquity, single_stance_lean):
    """A report's signatures, left and right alike except the left single stance's."""
    rows = []
    for side in ("left", "right"):
        rows += [
            {"name": "pelvic_obliquity_range", "side": side, "value": obliquity_range},
            {"name": "single_stance_pelvic_obliquity", "side": side, "value": single_stance_obliquity if side == "left" else -1.0},
            {"name": "single_stance_trunk_lateral_lean", "side": side, "value": single_stance_lean if side == "left" else -1.0},
        ]
    return {"signatures": rows}


def test_trendelenburg_needs_the_range_the_right_side_drop_and_the_lean_over_the_weak_left_limb():
    _, shows = CRITERIA["trendelenburg"]
    assert shows(run(14.0, 3.0, 2.0), None)
    assert not shows(run(10.0, 3.0, 2.0), None), "range at most 12.4°"
    assert not shows(run(14.0, -3.0, 2.0), None), "the left hemipelvis drops: the weak side's own"
    assert not shows(run(14.0, 3.0, -2.0), None), "the trunk leans away from the weak side"
    assert not shows({"signatures": []}, None)
