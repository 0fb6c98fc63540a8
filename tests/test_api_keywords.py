"""Every public figure (class and builder) and every panel factory: unknown keywords raise, every
parameter is documented in the numpydoc, and building then updating at the paper's parameters works.

(After python-control's test that loops over its plotting functions.)
"""

import inspect

import numpy as np
import pytest

from qcsep import paper, plots, widgets


def documented(obj) -> set[str]:
    """Parameter names of the numpydoc ``Parameters`` section ("a, b : float" names both)."""
    lines = inspect.getdoc(obj).splitlines()
    start = lines.index("Parameters") + 2
    assert set(lines[start - 1]) == {"-"}, f"{obj.__qualname__}: no numpydoc Parameters section"
    names = set()
    for line, following in zip(lines[start:], lines[start + 1 :] + [""]):
        if set(following) == {"-"}:  # the next section's title
            break
        if line and not line.startswith(" "):
            names |= {n.strip().lstrip("*") for n in line.split(" : ")[0].split(",")}
    return names


def parameters(func) -> dict[str, inspect.Parameter]:
    return {name: p for name, p in inspect.signature(func).parameters.items() if name != "self"}


# Small, fast options for the figures that run many simulations.
FAST = {
    plots.HysteresisFigure: dict(r_values=[0.4, 0.5, 0.6]),
    plots.BifurcationFigure: dict(r_values=[3.4, 4.3], transient=20, samples=4),
    plots.QuarterCarAnimation: dict(periods=1),
    plots.TimeResponseFigure: dict(periods=1),
    plots.AtlasFigure: dict(alpha_values=[3.0, 6.0], r_values=[0.5, 4.0], workers=1),
    plots.DesignChartFigure: dict(grid=30),
}
# The paper's parameters for each of its figures (qcsep.paper), as update() keywords.
PAPER = {
    plots.FrequencyResponseFigure: paper.FIG2,
    plots.StiffnessRatioFigure: paper.FIG3,
    plots.SeparationBoundaryFigure: paper.FIG4,
    plots.TwoBranchesFigure: paper.FIG5,
    plots.MassRatioSeriesFigure: {"xi": paper.FIG6["xi"]},
    plots.CriticalDampingFigure: {"xi": paper.FIG6["xi"]},
    plots.TimeResponseFigure: {**paper.FIG2, "r": 6.0},
    plots.QuarterCarAnimation: {**paper.FIG2, "r": 6.0, "frame": 3},
    plots.TwoWaySpringFigure: {k: paper.FIG2[k] for k in ("alpha", "eps", "xi")},
    plots.HighFrequencyFigure: {k: paper.FIG2[k] for k in ("alpha", "eps", "xi")},
}
FIGURES = list(plots.FIGURES.items())
IDS = [cls.__name__ for cls, _ in FIGURES]


def test_every_public_figure_is_in_the_table():
    public = {getattr(plots, n) for n in plots.__all__ if isinstance(getattr(plots, n), type) and issubclass(getattr(plots, n), plots.LiveFigure)}
    assert public - {plots.LiveFigure} == set(plots.FIGURES)
    assert all(f"{build.__name__}" in plots.__all__ for build in plots.FIGURES.values())


@pytest.mark.parametrize("cls, build", FIGURES, ids=IDS)
def test_no_catch_all_keywords(cls, build):
    for func in (cls.__init__, build):
        kinds = [p.kind for p in parameters(func).values()]
        assert inspect.Parameter.VAR_KEYWORD not in kinds and inspect.Parameter.VAR_POSITIONAL not in kinds, func.__qualname__


@pytest.mark.parametrize("cls, build", FIGURES, ids=IDS)
def test_unknown_keywords_raise(cls, build):
    with pytest.raises(TypeError, match="n_pionts"):
        build(n_pionts=10)


@pytest.mark.parametrize("cls, build", FIGURES, ids=IDS)
def test_every_parameter_is_documented(cls, build):
    doc = documented(build)
    assert set(parameters(build)) <= doc, sorted(set(parameters(build)) - doc)
    # The class takes the same options; they are documented with the builder it names.
    assert build.__name__ in inspect.getdoc(cls)
    assert set(parameters(cls.__init__)) <= doc, sorted(set(parameters(cls.__init__)) - doc)


@pytest.mark.slow
@pytest.mark.parametrize("cls, build", FIGURES, ids=IDS)
def test_build_then_update_at_the_paper_parameters(cls, build):
    fig = build(**FAST.get(cls, {}))
    assert isinstance(fig, cls) and fig.data is not None
    first = fig.summary()
    changes = {k: v for k, v in PAPER.get(cls, fig.params).items() if k in fig.params}
    assert changes
    assert fig.update(**changes) is fig
    assert {k: fig.params[k] for k in changes} == pytest.approx(changes)
    assert fig.summary() == first or cls not in PAPER  # the defaults are the paper's figure
    fig.figure.canvas.draw()
    with pytest.raises(ValueError, match="unknown parameter"):
        fig.update(n_pionts=3)


PANELS = [
    (widgets.frequency_response_panel, dict(nonlinear=False)),
    (widgets.stiffness_ratio_panel, {}),
    (widgets.separation_boundary_panel, {}),
    (widgets.two_branches_panel, {}),
    (widgets.mass_ratio_series_panel, {}),
    (widgets.time_response_panel, dict(periods=1)),
    (widgets.real_car_panel, {}),
    (widgets.explorer_panel, dict(periods=1)),
    (widgets.road_panel, dict(length_m=300.0)),
    (widgets.atlas_panel, dict(alpha_values=[3.0, 6.0], r_values=[0.5, 4.0])),
    (widgets.design_panel, dict(grid=30)),
]
PANEL_IDS = [f.__name__ for f, _ in PANELS]


def test_every_panel_factory_is_in_the_list():
    factories = {getattr(widgets, n) for n in widgets.__all__ if n.endswith("_panel")}
    assert factories == {f for f, _ in PANELS}


@pytest.mark.parametrize("factory, fast", PANELS, ids=PANEL_IDS)
def test_panel_factory_keywords_documented_and_checked(factory, fast):
    doc = documented(factory)
    assert set(parameters(factory)) <= doc, sorted(set(parameters(factory)) - doc)
    with pytest.raises((TypeError, ValueError), match="figsise"):
        factory(figsise=(5, 3))


@pytest.mark.slow
@pytest.mark.parametrize("factory, fast", PANELS, ids=PANEL_IDS)
def test_panel_build_then_set_at_the_paper_parameters(factory, fast):
    panel = factory(**fast)
    values = {k: v for k, v in paper.FIG2.items() if k in panel.sliders}
    if factory is widgets.two_branches_panel:
        values = {k: v for k, v in paper.FIG5.items() if k in panel.sliders}
    if factory is widgets.real_car_panel:
        values = {"speed_kmh": 80.0}
    count = panel.updates
    panel.set(**values)
    assert panel.updates == count + 1 and panel.last_error is None
    assert all(np.isclose(panel.values()[k], v) for k, v in values.items())
    with pytest.raises(ValueError, match="no slider"):
        panel.set(n_pionts=3)
