"""The ``wingflutter`` command line. Each command lives in its own module."""

from __future__ import annotations

import click
import matplotlib

from wingflutter import __version__
from wingflutter.cli.compare_cmd import compare_command
from wingflutter.cli.paper_cmd import paper_command
from wingflutter.cli.planform_cmd import planform_command
from wingflutter.cli.solve_cmd import demo_command, solve_command
from wingflutter.cli.sweep_cmd import sweep_command


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="wingflutter")
def cli() -> None:
    """Aeroelastic flutter analysis of aircraft wings for preliminary design."""


cli.add_command(solve_command)
cli.add_command(demo_command)
cli.add_command(sweep_command)
cli.add_command(paper_command)
cli.add_command(compare_command)
cli.add_command(planform_command)


def main() -> None:
    """Console-script entry point."""
    # The command line only writes figure files: a non-interactive backend, chosen here and
    # nowhere else, so the library leaves the choice to the user's own session.
    matplotlib.use("Agg")
    cli(prog_name="wingflutter")


if __name__ == "__main__":
    main()
