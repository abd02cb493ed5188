"""The verified path (engine, protocol, edge/fog runtime) imports without torch."""

import subprocess
import sys


def test_verified_path_imports_without_torch():
    code = ("import sys\n"
            "import branchguard.engine, branchguard.protocol, branchguard.runtime.edge\n"
            "import branchguard.runtime.fog, branchguard.runtime.demo, branchguard.cli.main\n"
            "assert 'torch' not in sys.modules, 'torch was imported'\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
