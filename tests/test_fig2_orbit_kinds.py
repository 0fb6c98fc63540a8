"""Fig. 2 marks the r values with no steady orbit by their kind instead of drawing a max Xt.

The figure must draw what :func:`qcsep.frequency_sweep` says, computed here on its own: the solid
curve only through periodic points, one mark per quasi-periodic, chaotic or unsettled point at the
foot of the axes, and a legend entry only for a kind that is drawn.
"""

from __future__ import annotations

import numpy as np

from qcsep import Suspension, frequency_sweep, plots

MARKS = {"nonlinear_quasi": "quasi-periodic", "nonlinear_chaotic": "chaotic", "nonlinear_unsettled": "unconverged"}


def _drawn(fig):
    x, y = fig.artists["nonlinear"].get_data()
    return np.asarray(x, float), np.asarray(y, float)


def test_low_damping_fig2_marks_each_kind_and_draws_no_number_for_them():
    car = Suspension(6, 4, 0.05)
    fig = plots.frequency_response_figure(car, r_max=10.0, nonlinear_points=12, title=False)
    sweep = frequency_sweep(car, np.linspace(10.0 / 12, 10.0, 12), progress=False)
    kinds = set(sweep.kind)
    assert "periodic" in kinds and kinds - {"periodic"}, kinds  # the case must have both
    x, y = _drawn(fig)
    assert np.allclose(x, sweep.r)
    periodic = sweep.kind == "periodic"
    assert np.allclose(y[periodic], np.minimum(sweep.max_xt[periodic], 1e6))
    assert np.all(np.isnan(y[~periodic]))  # no number drawn where there is no steady orbit
    labels = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    for name, kind in MARKS.items():
        mx, my = fig.artists[name].get_data()
        assert np.allclose(np.asarray(mx, float), sweep.r[sweep.kind == kind])
        assert np.all(np.asarray(my, float) < 0.1)  # at the foot, in axes units
        assert fig.artists[name].get_transform() == fig.ax.get_xaxis_transform()
        assert (fig.artists[name].get_label() in labels) == bool(np.any(sweep.kind == kind))


def test_well_damped_fig2_has_one_curve_and_no_marks_in_its_legend():
    fig = plots.frequency_response_figure(Suspension(6, 4, 0.4), nonlinear_points=15, title=False)
    x, y = _drawn(fig)
    assert np.all(np.isfinite(y)) and x.size == 15
    labels = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    for name in MARKS:
        assert len(fig.artists[name].get_xdata()) == 0
        assert fig.artists[name].get_label() not in labels
    # Moving to low damping brings the marks and their legend entries; moving back removes them.
    fig.update(xi=0.05)
    labels = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    assert any(fig.artists[n].get_label() in labels for n in MARKS)
    fig.update(xi=0.4)
    labels = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    assert not any(fig.artists[n].get_label() in labels for n in MARKS)
