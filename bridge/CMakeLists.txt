# bridge: lattice parameters <-> continuum properties (filled in by the bridge issue).
