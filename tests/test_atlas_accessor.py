"""The ``ds.qcsep`` accessor of an atlas Dataset, and the atlas figure of any .sel/.isel slice.

The boundary is checked against paths that do not read the atlas: the linear one against the
separation points of eq. (5) (qcsep.separation_points, roots of the closed form), the swept one
against qcsep.frequency_sweep of the same row.
"""

import numpy as np
import pytest

import qcsep

xarray = pytest.importorskip("xarray")

ALPHA = [4.0, 6.0]
R = [0.5, 2.0, 3.5, 4.5, 5.5, 7.0]
EPS, XI = [4.0, 8.0], [0.2, 0.4]


@pytest.fixture(scope="module")
def ds():
    return qcsep.atlas(alpha=ALPHA, r=R, eps=EPS, xi=XI, progress=False, workers=1)


def test_the_accessor_is_registered_by_computing_an_atlas(ds):
    assert hasattr(ds, "qcsep") and hasattr(xarray.Dataset({}), "qcsep")


@pytest.mark.parametrize("cut", [dict(eps=8.0, xi=0.4), dict(eps=4.0), dict(xi=0.2)])
def test_atlas_figure_of_a_sel_slice_draws_that_slice(ds, cut):
    part = ds.sel(**cut)
    fig = qcsep.plots.atlas_figure(dataset=part)
    assert fig.params["eps"] == cut.get("eps", EPS[0]) and fig.params["xi"] == cut.get("xi", XI[0])
    expected = ds.sel(eps=fig.params["eps"], xi=fig.params["xi"]).up_flight_fraction.values  # (alpha, r)
    np.testing.assert_array_equal(fig.artists["up_mesh"].get_array().reshape(expected.shape), expected)
    assert not fig.data.computed


def test_the_accessor_plots_an_isel_slice_with_one_alpha(ds):
    fig = ds.isel(alpha=1, eps=0, xi=1).qcsep.plot()
    assert fig.params == {"eps": EPS[0], "xi": XI[1], "y0": 1.0}
    np.testing.assert_array_equal(fig.data.alpha, [ALPHA[1]])
    np.testing.assert_array_equal(fig.data.cells["down_flight_fraction"], ds.isel(alpha=[1], eps=0, xi=1).down_flight_fraction.values)


def test_linear_boundary_is_the_first_grid_r_inside_a_separation_band(ds):
    boundary = ds.qcsep.boundary("linear")
    assert boundary.dims == ("eps", "xi", "alpha")
    for eps in EPS:
        for xi in XI:
            for alpha in ALPHA:
                points = qcsep.separation_points(qcsep.Suspension(alpha, eps, xi))
                # In contact from r = 0, the wheel separates past every odd-numbered separation point.
                inside = [r for r in R if np.count_nonzero(points < r) % 2 == 1]
                expected = inside[0] if inside else np.nan
                np.testing.assert_equal(float(boundary.sel(eps=eps, xi=xi, alpha=alpha)), expected)


def test_swept_boundary_is_where_the_sweep_first_flies(ds):
    car = qcsep.Suspension(6.0, 4.0, 0.4)
    sweep = qcsep.frequency_sweep(car, R)
    expected = sweep.r[sweep.flight_fraction > 0][0]
    assert float(ds.qcsep.boundary("up").sel(eps=4.0, xi=0.4, alpha=6.0)) == expected
    # A slice has the boundary of its own cells.
    assert float(ds.sel(eps=4.0, xi=0.4).qcsep.boundary().squeeze().sel(alpha=6.0)) == expected


def test_the_accessor_refuses_what_is_not_an_atlas(ds):
    with pytest.raises(ValueError, match="source must be one of"):
        ds.qcsep.boundary("sideways")
    with pytest.raises(ValueError, match="lacks the coordinates"):
        xarray.Dataset({"x": ("r", [1.0])}, coords={"r": [1.0]}).qcsep.boundary()
    with pytest.raises(ValueError, match="lacks"):
        qcsep.plots.atlas_figure(dataset=ds.drop_vars("bistable"))
