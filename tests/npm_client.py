"""The npm clients the end-to-end tests run (Foxglove's reference client,
its MCAP reader): installed with `npm ci` from a test folder's
package-lock.json into the build tree on first use."""
import os
import shutil
import subprocess


def npm_dir(build, name, source_dir, script, marker, check):
    """The folder build/npm-NAME holding source_dir's packages and script;
    marker is a path under node_modules that shows they are installed."""
    d = os.path.join(build, f"npm-{name}")
    if not os.path.exists(os.path.join(d, "node_modules", marker)):
        os.makedirs(d, exist_ok=True)
        for f in ("package.json", "package-lock.json"):
            shutil.copy(os.path.join(source_dir, f), d)
        r = subprocess.run(["npm", "ci", "--no-audit", "--no-fund", "--silent"], cwd=d,
                           capture_output=True, text=True, timeout=600)
        check(r.returncode == 0, f"npm ci installs {name}'s packages ({r.stderr.strip()[-300:]})")
    shutil.copy(os.path.join(source_dir, script), d)
    return d
