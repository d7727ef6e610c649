"""The `hri` command. Each subcommand lives beside the code it drives and is registered here."""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import typer  # noqa: E402

from hri.errors import InputError  # noqa: E402
from sim.errors import SceneError  # noqa: E402

app = typer.Typer(no_args_is_help=True, add_completion=False, help="HRI framework and its simulation harness.")

# --- registrations (one line per subcommand; keep imports of heavy libraries inside the commands) ---
from evaluation.commands import compare_command, eval_command  # noqa: E402

app.command("eval")(eval_command)
from sim.cli import render_command  # noqa: E402

app.command("render")(render_command)
app.command("compare")(compare_command)
from evaluation.fuse_command import fuse_command  # noqa: E402

app.command("fuse")(fuse_command)
from hri.perception.cli import detect_command  # noqa: E402

app.command("detect")(detect_command)
from evaluation.suites.uoi import uoi_data_command  # noqa: E402

app.command("uoi-data")(uoi_data_command)
from hri.pointing.cli import point_command  # noqa: E402

app.command("point")(point_command)
from hri.verbal.cli import parse_command, verbal_app  # noqa: E402

app.command("parse")(parse_command)
app.add_typer(verbal_app, name="verbal")


def main() -> None:
    """Console entry point: user errors print one line and exit with code 2."""
    try:
        app(standalone_mode=True)
    except (InputError, SceneError) as err:
        typer.echo(f"error: {err}", err=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
