"""No label collides: every figure at the paper's parameters and at the extreme slider values.

A collision is a text whose bounding box overlaps the legend, another text, or a drawn curve
(tests/label_check.py measures it on the rendered Agg figure). Legends list only what is drawn.
"""

import pytest
from label_check import collisions

from qcsep import plots
from qcsep._validate import TABLE1_RANGES

# Integration checks (every slider end of every panel drawn and checked for collisions): `make test` runs them, the fast inner loop does not.
pytestmark = pytest.mark.slow

A_LO, A_HI = TABLE1_RANGES["alpha"]
X_LO, X_HI = TABLE1_RANGES["xi"]
E_LO, E_HI = TABLE1_RANGES["eps"]


@pytest.mark.parametrize("name", sorted(plots.PAPER_FIGURES))
def test_paper_figures_have_no_collisions(name):
    fig = plots.paper_figures()[name] if name != "fig2_frequency_response" else plots.frequency_response_figure()
    assert collisions(fig.figure) == []


CASES = [
    ("fig2 alpha=1", lambda: plots.frequency_response_figure(plots.Suspension(A_LO, 4, 0.4), nonlinear=False)),
    ("fig2 alpha=10", lambda: plots.frequency_response_figure(plots.Suspension(A_HI, 4, 0.4), nonlinear=False)),
    ("fig2 xi=0.05", lambda: plots.frequency_response_figure(plots.Suspension(6, 4, 0.05), nonlinear=False)),
    ("fig2 xi=2 y0=2", lambda: plots.frequency_response_figure(plots.Suspension(6, 4, X_HI, 2.0), nonlinear=False)),
    ("fig2 y0=0.8", lambda: plots.frequency_response_figure(plots.Suspension(6, 4, 0.4, 0.8), nonlinear=False)),
    ("fig3 10 vs 1", lambda: plots.stiffness_ratio_figure(A_LO, A_HI, 4, 0.4)),
    ("fig3 6 vs 5.9", lambda: plots.stiffness_ratio_figure(5.9, 6.0, 4, 0.4)),
    ("fig4 P at alpha max", lambda: plots.separation_boundary_figure(4, 0.4, 1.0, 3.0, A_HI)),
    ("fig4 xi=0", lambda: plots.separation_boundary_figure(4, X_LO, 1.0, 3.0, 2.0)),
    ("fig5 alpha=2.5", lambda: plots.two_branches_figure(2.5, 4, 0.2)),
    ("fig5 alpha=1 xi=0.05", lambda: plots.two_branches_figure(A_LO, 4, 0.05)),
    ("fig5 eps max", lambda: plots.two_branches_figure(3, E_HI, 0.2)),
    ("time r=4", lambda: plots.time_response_figure(plots.Suspension(6, 4, 0.4), r=4.0)),
    ("time r=6", lambda: plots.time_response_figure(plots.Suspension(6, 4, 0.4), r=6.0)),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_figures_at_extreme_slider_values_have_no_collisions(case):
    _, build = case
    assert collisions(build().figure) == []


def test_fig2_legend_lists_unconverged_points_only_when_there_are_some():
    fig = plots.frequency_response_figure(nonlinear_points=11)  # paper car: every steady state converges
    labels = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    assert fig.sweep.converged.all()
    assert not any("no periodic steady state" in s for s in labels)
    assert any(s.startswith("nonlinear (switching)") for s in labels)


# The slider panels of notebooks 02-07, at their own figure sizes: every slider at both ends of
# its range (the others at the panel's defaults), every figure of the panel checked.
PANELS = {
    "02 Fig. 2": lambda w: w.frequency_response_panel(nonlinear=False),
    "03 Fig. 3": lambda w: w.stiffness_ratio_panel(),
    "04 Fig. 4": lambda w: w.separation_boundary_panel(),
    "05 Fig. 5": lambda w: w.two_branches_panel(),
    "06 Fig. 6": lambda w: w.mass_ratio_series_panel(),
    "07 time": lambda w: w.time_response_panel(),
}


@pytest.mark.parametrize("name", sorted(PANELS))
def test_panel_figures_at_every_slider_end_have_no_collisions(name):
    from qcsep import widgets

    panel = PANELS[name](widgets)
    defaults = panel.values()
    found = []
    for slider, s in panel.sliders.items():
        for value in (s.min, s.max):
            panel.set(**{**defaults, slider: value})
            found += [f"{slider} = {value:g}, {fig.name}: {c}" for fig in panel.figures for c in collisions(fig.figure)]
    panel.set(**defaults)
    found += [f"defaults, {fig.name}: {c}" for fig in panel.figures for c in collisions(fig.figure)]
    assert found == []


# Notebook 11's figures at the notebook's parameters, the values its last cell moves them to, and
# the ends of Table 1.
NOTEBOOK11 = [
    ("invariant 9, 8", lambda: plots.damping_invariant_figure(alpha=9, eps=8)),
    ("invariant 6, 4", lambda: plots.damping_invariant_figure(alpha=9, eps=8).update(alpha=6, eps=4)),
    ("invariant 1, 20", lambda: plots.damping_invariant_figure(alpha=A_LO, eps=E_HI)),
    ("invariant 10, 2", lambda: plots.damping_invariant_figure(alpha=A_HI, eps=E_LO)),
    ("high frequency 6, 4, 0.4", lambda: plots.high_frequency_figure(alpha=6, eps=4, xi=0.4)),
    ("high frequency 1, 20, 2", lambda: plots.high_frequency_figure(alpha=A_LO, eps=E_HI, xi=X_HI)),
    ("high frequency 10, 2, 0.05", lambda: plots.high_frequency_figure(alpha=A_HI, eps=E_LO, xi=0.05)),
    ("critical damping 0.3", lambda: plots.critical_damping_figure(xi=0.3)),
    ("critical damping 0.25", lambda: plots.critical_damping_figure(xi=0.3).update(xi=0.25)),
    ("critical damping 0.05", lambda: plots.critical_damping_figure(xi=0.05)),
    ("critical damping 0.45", lambda: plots.critical_damping_figure(xi=0.45)),
    ("two-way spring r = 6", lambda: plots.two_way_spring_figure(alpha=6, eps=4, xi=0.4, r=6.0)),
    ("two-way spring r = 5", lambda: plots.two_way_spring_figure(alpha=6, eps=4, xi=0.4, r=6.0).update(r=5.0)),
    ("hysteresis", lambda: plots.hysteresis_figure(alpha=3, eps=8, xi=0.08)),
    ("bifurcation", lambda: plots.bifurcation_figure(alpha=3, eps=8, xi=0.08)),
]


@pytest.mark.parametrize("case", NOTEBOOK11, ids=[c[0] for c in NOTEBOOK11])
def test_notebook11_figures_have_no_collisions(case):
    _, build = case
    assert collisions(build().figure) == []
