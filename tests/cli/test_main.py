"""The command line's shell: version, help, and the bad-input contract."""

import subprocess
import sys

import pytest

import robotol
from robotol.cli import build_parser, main


def test_version_flag_prints_package_version(capsys):
    try:
        main(["--version"])
    except SystemExit as stop:
        assert stop.code == 0
    assert capsys.readouterr().out.strip() == f"robotol {robotol.__version__}"


def test_no_command_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "usage: robotol" in capsys.readouterr().err


def test_python_dash_m_runs_the_same_cli():
    completed = subprocess.run(
        [sys.executable, "-m", "robotol", "--version"], capture_output=True, text=True, check=False
    )
    assert completed.returncode == 0
    assert completed.stdout.strip() == f"robotol {robotol.__version__}"


def test_closed_pipe_ends_quietly(capfd, monkeypatch):
    import robotol.cli.arrays as arrays_command

    def write_into_a_closed_pipe(arguments):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(arrays_command, "_list", write_into_a_closed_pipe)
    assert main(["arrays", "list"]) == 0
    captured = capfd.readouterr()
    assert "Traceback" not in captured.err
    assert captured.err == ""


def _modules_loaded_by(arguments):
    code = (
        "import sys\n"
        "from robotol.cli import main\n"
        f"try:\n    main({arguments!r})\nexcept SystemExit:\n    pass\n"
        "loaded = sorted(m for m in ('numpy', 'scipy', 'matplotlib', 'pydantic') if m in sys.modules)\n"
        "print('loaded:', ' '.join(loaded))\n"
    )
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return completed.stdout.splitlines()[-1].removeprefix("loaded:").strip()


def test_a_subcommand_loads_only_its_own_stage():
    assert _modules_loaded_by(["--version"]) == ""
    assert "matplotlib" not in _modules_loaded_by(["fk", "planar2", "--joints-deg", "0", "0"])
    assert "matplotlib" not in _modules_loaded_by(["arrays", "list"])


def test_help_and_unknown_commands_still_list_every_subcommand(capsys):
    with pytest.raises(SystemExit):
        main(["-h", "fk"])
    assert "optimize" in capsys.readouterr().out
    with pytest.raises(SystemExit) as raised:
        main(["frobnicate"])
    assert raised.value.code == 2
    error = capsys.readouterr().err
    assert "'paper'" in error and "'run'" in error and error.count("\n") == 1


@pytest.mark.parametrize("command", ["fk", "robots", "arrays", "run", "validate", "analyze"])
def test_every_subcommand_has_a_description_in_its_help(capsys, command):
    parser = build_parser((command,))
    subparser = parser._subparsers._group_actions[0].choices[command]
    assert subparser.description and len(subparser.description) > 40
    assert any(action.help for action in parser._subparsers._group_actions[0]._choices_actions)


def test_joints_deg_help_says_prismatic_joints_take_the_length_unit(capsys):
    with pytest.raises(SystemExit):
        main(["fk", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert "the robot's length unit (robotol robots show NAME) for a prismatic joint" in help_text


def test_run_help_offers_a_seed(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    assert "--seed N" in capsys.readouterr().out
