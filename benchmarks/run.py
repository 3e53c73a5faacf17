#!/usr/bin/env python3
"""Runs the riskplan benchmark suite: `python benchmarks/run.py [--quick] [--json]`."""
from riskplan.bench import main

raise SystemExit(main())
