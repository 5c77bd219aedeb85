"""Shared matplotlib set-up (Agg, no display) and saving a figure as a PNG in the report's
figure folder under a file-system-safe name."""
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 100


class Figures:
    """The figure folder of one report; names are made unique and safe."""

    def __init__(self, folder, link_prefix):
        self.folder = folder          # absolute path of the folder
        self.link_prefix = link_prefix  # its path relative to the report file
        self.used = set()
        os.makedirs(folder, exist_ok=True)

    def save(self, fig, name, title, caption=""):
        base = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "figure"
        stem, k = base, 2
        while stem in self.used:
            stem, k = f"{base}_{k}", k + 1
        self.used.add(stem)
        fig.savefig(os.path.join(self.folder, stem + ".png"), dpi=DPI)
        plt.close(fig)
        return {"src": f"{self.link_prefix}/{stem}.png", "title": title, "caption": caption}

    def remove_stale(self):
        """Deletes PNGs in the folder this report did not write (left by an earlier report
        of the same directory), so the folder holds exactly the figures linked."""
        for name in os.listdir(self.folder):
            if name.endswith(".png") and name[:-4] not in self.used:
                os.remove(os.path.join(self.folder, name))
