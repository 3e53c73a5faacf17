from riskplan.cli import main

# Guarded: a worker process of the local or Dask executors ('spawn') imports the parent's main
# module as __mp_main__, and must not run the command line again.
if __name__ == "__main__":
    raise SystemExit(main())
