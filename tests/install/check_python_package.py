"""The installed Python package, imported from the prefix alone (tests/install/run_install_test.cmake):
it must load the prefix's shared library, find the prefix's commands and run the observer.

    python3 check_python_package.py PREFIX MODEL CERT   prints "outside python: ok" or raises"""
import os
import sys

import wg2_ndo

prefix, model, certificate = sys.argv[1:4]
library = wg2_ndo.library_path()
assert os.path.realpath(library).startswith(os.path.realpath(prefix)), library
assert os.path.isfile(wg2_ndo.command("wg2-replay")), wg2_ndo.command("wg2-replay")
observer = wg2_ndo.Observer.from_files(model, certificate)
for _ in range(100):
    estimate = observer.step([0.1, -0.05], [0.0, 0.0], [0.01, 0.0])
assert not estimate.fault, estimate
print("outside python: ok", library, wg2_ndo.load_model(model).joint_names)
