"""What every figure module shares: the line styles of nonlinear and linearised results, the
failed-points note, and saving. No backend is chosen here: importing the package must not switch a
notebook's backend; the CLI (report writing) picks the non-interactive one."""
import matplotlib.pyplot as plt

NONLINEAR = dict(marker="o", ms=3, lw=0, color="C0", label="nonlinear (Exudyn rig)")
LINEAR = dict(ls="--", lw=1.5, color="C3", label="linearised (thesis eq.)")

__all__ = ["plt", "NONLINEAR", "LINEAR", "ok_rows", "failed_note", "save"]


def ok_rows(df):
    return df[df["status"] == "ok"]


def failed_note(ax, df):
    n = int((df["status"] != "ok").sum())
    if n:
        ax.text(0.01, 0.02, f"{n} point(s) failed: see data.csv", transform=ax.transAxes, fontsize=8, color="red")


def save(fig, path):
    fig.savefig(path, dpi=120)
    plt.close(fig)
