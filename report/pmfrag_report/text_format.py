"""Number and verdict formatting shared by the HTML and Markdown writers."""
import math


def num(x, digits=6):
    if x is None:
        return ""
    if isinstance(x, float) and not math.isfinite(x):
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    return f"{x:.{digits}g}"


def verdict_line(checks):
    passed = sum(1 for c in checks if c["pass"])
    return passed, len(checks) - passed


def kind_title(kind):
    return {"calibration": "Calibration", "wave_validation": "Wave validation",
            "static_validation": "Static validation",
            "run": "Run"}.get(kind, kind.replace("_", " ").capitalize() or "Report")
