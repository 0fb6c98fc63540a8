"""The one progress-bar policy (tqdm): ``progress=True`` shows it at once, None after 2 s, False never.

Every long computation (sweeps, Poincare samples, road drives, Monte Carlo, the atlas) takes the
same ``progress`` argument and builds its bar here, so the rule is written once.
"""

from __future__ import annotations

from typing import Any

#: A bar with ``progress=None`` appears only for runs longer than this, in s: a slider redraw stays silent.
DELAY_S = 2.0


def progress_bar(iterable: Any = None, *, total: int | None = None, desc: str, progress: bool | None, unit: str = "it") -> Any:
    """A tqdm bar over ``iterable`` (or one to ``update`` by hand, of ``total``) following the policy above.

    Parameters
    ----------
    iterable : iterable, optional
        What to iterate over; None for a bar advanced with ``bar.update(n)``.
    total : int, optional
        Number of steps (default ``len(iterable)``).
    desc : str
        The bar's label.
    progress : bool or None
        True: shown at once; None: shown after :data:`DELAY_S`; False: never (tqdm disabled).
    unit : str, default "it"
        The steps' unit.

    Returns
    -------
    tqdm.auto.tqdm

    Examples
    --------
    >>> bar = progress_bar(range(3), desc="demo", progress=False)
    >>> list(bar), bar.disable
    ([0, 1, 2], True)
    """
    from tqdm.auto import tqdm  # loaded with the first long computation, not at import qcsep

    return tqdm(iterable, total=total, desc=desc, unit=unit, delay=0.0 if progress else DELAY_S, disable=progress is False, leave=False)
