"""The README's test command is the one CI runs, and its main-job command names real studies."""

from pathlib import Path
import re

ROOT = Path(__file__).resolve().parent.parent


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```bash\n(.*?)\n```", readme, flags=re.S)
    test_cmd = next(b for b in blocks if "pytest" in b)
    ci_lines = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert test_cmd.strip() in ci_lines


def test_main_job_command_runs_the_thesis_studies():
    readme = (ROOT / "README.md").read_text()
    assert "cjoint run studies/thesis" in readme
    assert any((ROOT / "studies" / "thesis").glob("*.yaml"))


def test_layout_section_names_every_package():
    """The README's Layout block names each package of runner/ and fmu_src/ (a new one must be described)."""
    readme = (ROOT / "README.md").read_text()
    layout = readme[readme.index("## Layout"):]
    block = re.search(r"```\n(.*?)\n```", layout, flags=re.S).group(1)
    packages = [f"{top}/{p.name}/" for top in ("runner", "fmu_src") for p in sorted((ROOT / top).iterdir())
                if (p / "__init__.py").is_file()]
    assert packages, "no packages found"
    missing = [p for p in packages if p not in block]
    assert not missing, f"README's Layout does not name {missing}"
