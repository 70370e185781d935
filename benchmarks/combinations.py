"""The combinations table on its own (make combinations): every skin within physical
bounds and the default (blistercli/workflows/combinations.py), printed as the section
`blister paper` puts in docs/paper-comparison.md."""
import sys
import tempfile

from blistercli.reports.paper import skins_section
from blistercli.workflows import combinations


def main():
    with tempfile.TemporaryDirectory() as tmp:
        print("\n".join(skins_section(combinations.scan(tmp, n_jobs=2))))


if __name__ == "__main__":
    sys.exit(main())
