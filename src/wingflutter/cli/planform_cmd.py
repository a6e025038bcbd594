"""``wingflutter planform-study``: the seed paper's planform question with the spanwise wing model."""

from __future__ import annotations

import math
import os
from pathlib import Path

import click

from wingflutter.cli.common import input_errors


def check_options(speed_step: float, aspect_ratios: tuple[float, ...]) -> None:
    """Refuse NaN options, which click's range checks let through (every comparison with NaN is false)."""
    from wingflutter.core.validate import InputError

    if not math.isfinite(speed_step):
        raise InputError(f"--speed-step must be a finite speed step [m/s], got {speed_step!r}")
    for value in aspect_ratios:
        if not math.isfinite(value):
            raise InputError(f"--aspect-ratio must be a finite aspect ratio, got {value!r}")


def check_writable(out: Path) -> None:
    """Refuse an ``--out`` that cannot be created, before minutes of computing, without creating it.

    The nearest existing ancestor of ``out`` must be a folder this process may write into
    (``out`` itself, when it exists, must be a folder).
    """
    from wingflutter.core.validate import InputError

    folder = Path(out).absolute()
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise InputError(f"cannot write {out}: {folder} is not a directory")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"cannot write {out}: permission denied in {folder}")


@click.command("planform-study")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=Path("wingflutter-planform-study"),
              show_default=True, help="Folder for planform_study.csv/.md/.json and planform_study.png.")
@click.option("--speed-step", type=click.FloatRange(min=0.01, max=50.0), default=2.0, show_default=True,
              help="Step of the speed sweep up to 250 m/s [m/s]; p-k refines each crossing exactly.")
@click.option("--aspect-ratio", "aspect_ratios", type=click.FloatRange(min=1.0, max=30.0), multiple=True,
              help="Aspect ratio to study (repeat the option for several); default 4, 5, ..., 10.")
@input_errors
def planform_command(out: Path, speed_step: float, aspect_ratios: tuple[float, ...]) -> None:
    """Rectangular vs trapezoidal vs elliptical wings at matched area and aspect ratio (strip theory)."""
    from wingflutter.campaign.planform_study import ASPECT_RATIOS, run_study, table_markdown, write_study

    check_options(speed_step, aspect_ratios)
    check_writable(out)
    rows = run_study(speed_step=speed_step, aspect_ratios=aspect_ratios or ASPECT_RATIOS)
    click.echo(table_markdown(rows), nl=False)
    for path in write_study(rows, out):
        click.echo(f"wrote {path}")
