"""The standard analysis of a rotor-bearing system (magsus.systems.rotor.analyze): its
result protocol and the prose it gives the report."""


def test_pole_formatting_for_the_report():
    """Poles print as prose (conjugate pairs once, with +-), not as numpy arrays."""
    from magsus.systems.rotor.analysis import fmt_poles

    assert fmt_poles([-16442, -91.5 - 21.7j, -91.5 + 21.7j, 216.8]) == "-16442, -91.5 +- 21.7j, 217"


def test_rotor_analysis_result_protocol():
    """ok when the central equilibrium is stable (our single-magnet design); the printed
    two-magnet gains leave it unstable (not ok)."""
    from magsus.systems.rotor import analyze

    res = analyze("single-magnet")
    assert res.ok and res.status == "stable" and res.status in res.STATUSES
    assert "central equilibrium at 0 rpm is stable" in res.message
    d = res.to_dict()
    assert d["ok"] is True and d["status"] == "stable"
    assert "audit" not in d and "sweep" not in d and d["stability_conditions_eq20"]
    pub = analyze("two-magnet", gains="published")
    assert not pub.ok and pub.status == "unstable"
    assert "is unstable" in pub.message
    assert pub.to_dict()["audit"]["status"] == "misses-design-poles"
