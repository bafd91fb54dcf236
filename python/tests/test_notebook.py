"""examples/notebooks/case4.ipynb runs headless (nbclient, Debian's python3-nbclient) from
top to bottom without an error, so it cannot rot; its own asserts check its numbers."""
import os

os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # the kernel's debugger notice on stderr

import pytest

nbformat = pytest.importorskip("nbformat", reason="needs python3-nbformat")
nbclient = pytest.importorskip("nbclient", reason="needs python3-nbclient")


def test_case4_notebook_runs(source_dir, tmp_path):
    notebook = nbformat.read(source_dir / "examples" / "notebooks" / "case4.ipynb", as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=120, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # The figures came out (one image per plotting cell).
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 5
