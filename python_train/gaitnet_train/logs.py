"""Training logs: one CSV row per iteration (appended and flushed, so a kill
loses nothing already written) and the same scalars in TensorBoard."""
import csv
from pathlib import Path

from tensorboardX import SummaryWriter


def _iteration(row):
    """The row's iteration, or None for a row torn by a kill during its append."""
    try:
        return int(row["iteration"]) if row.get(None) is None and None not in row.values() else None
    except (KeyError, TypeError, ValueError):
        return None


class RunLog:
    """``progress.csv`` and TensorBoard event files in ``folder``. On resume
    the CSV is cut back to the rows of iterations up to ``resume_iteration``
    (a row torn by a kill during its append is dropped)."""

    def __init__(self, folder, columns, resume_iteration=None):
        self.path = Path(folder) / "progress.csv"
        self.columns = list(columns)
        if resume_iteration is not None and self.path.exists():
            with open(self.path, newline="") as f:
                rows = [r for r in csv.DictReader(f) if _iteration(r) is not None and _iteration(r) <= resume_iteration]
            self._rewrite(rows)
        elif not self.path.exists() or resume_iteration is None:
            self._rewrite([])
        self.tb = SummaryWriter(str(Path(folder) / "tensorboard"))

    def _rewrite(self, rows):
        tmp = self.path.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=self.columns)
            w.writeheader()
            w.writerows(rows)
        tmp.replace(self.path)

    def write(self, row):
        with open(self.path, "a", newline="") as f:
            csv.DictWriter(f, fieldnames=self.columns).writerow({k: row.get(k, "") for k in self.columns})
        for k, v in row.items():
            if isinstance(v, (int, float)) and k != "iteration":
                self.tb.add_scalar(k, v, row["samples"])
        self.tb.flush()

    def close(self):
        self.tb.close()
