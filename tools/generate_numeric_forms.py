"""Write qcsep/linear/_numeric_forms.py: the numpy code of the closed forms, from the sympy derivation.

Run it after changing a derivation in qcsep/linear/symbolic.py or qcsep/linear/stable_forms.py (tests/test_symbolic.py
fails, naming this command, while the committed module and the derivation differ):

    python tools/generate_numeric_forms.py          # (re)write the module
    python tools/generate_numeric_forms.py --check  # exit 1 if it is not what the derivation writes
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from qcsep.linear import _numeric_codegen  # noqa: E402  (the repository's qcsep, not an installed one)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only compare; exit 1 when the module is stale")
    args = parser.parse_args()
    target = _numeric_codegen.TARGET
    if args.check:
        stale = not target.exists() or target.read_text() != _numeric_codegen.module_source()
        print(f"{target.name}: {'stale, run ' + _numeric_codegen.COMMAND if stale else 'up to date'}")
        return 1 if stale else 0
    changed = _numeric_codegen.write()
    print(f"{target}: {'written' if changed else 'unchanged'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
