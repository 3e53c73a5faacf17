"""Faults injected and what each gives (issue 18): the rows of docs/robustness.md that
test_hardening_faults.py checks. A plain module: the docs renderer imports it too."""

T = "tests/py/hardening/test_hardening_faults.py::"

CASES = [
    dict(id="refine-full-disk", input="the output folder's disk fills while `refine` writes a trajectory "
         "(RLIMIT_FSIZE in the child, as `ulimit -f`: Python ignores SIGXFSZ, so writes fail with EFBIG)",
         how="riskplan refine SC --candidates C --out-dir OUT", exit=4, message="File too large",
         test=T + "test_refine_on_a_full_disk_keeps_the_old_set"),
    dict(id="model-full-disk", input="the disk fills while `model` writes `roadmap.json` of a changed model over an old one, "
         "after the new PPDDL files",
         how="riskplan model SC --map MAP --out-dir OUT", exit=4, message="File too large",
         test=T + "test_model_on_a_full_disk_keeps_the_old_set"),
    dict(id="map-full-disk", input="the disk fills while `map` writes the octree",
         how="riskplan map SC --out OUT/map.ot", exit=4, message="File too large",
         test=T + "test_map_on_a_full_disk_leaves_no_file"),
    dict(id="store-full-disk", input="the store's disk fills while `run` adds runs to it",
         how="riskplan run SC --runs N --out OUT", exit=4, message="cannot write the store",
         test=T + "test_a_full_disk_for_the_store_keeps_the_stored_runs"),
    dict(id="refine-read-only-out", input="a read-only output folder for `refine` (root without "
         "CAP_DAC_OVERRIDE, folder mode 0555)",
         how="riskplan refine SC --candidates C --out-dir OUT", exit=4, message="Permission denied",
         test=T + "test_read_only_output_folders"),
    dict(id="model-read-only-out", input="a read-only output folder for `model`",
         how="riskplan model SC --map MAP --out-dir OUT", exit=4, message="Permission denied",
         test=T + "test_read_only_output_folders"),
    dict(id="map-read-only-out", input="a read-only output folder for `map`",
         how="riskplan map SC --out OUT/map.ot", exit=4, message="Permission denied",
         test=T + "test_read_only_output_folders"),
    dict(id="store-read-only", input="a read-only folder holding the store of an earlier `run`",
         how="riskplan run SC --runs N --out OUT --db RO/riskplan.db", exit=4, message="riskplan.db: cannot",
         test=T + "test_a_read_only_store_is_bad_input_and_is_kept"),
    dict(id="refine-stale-trajectories", input="`refine` into a folder holding a trajectory of a plan "
         "an earlier run refined and this one does not", how="riskplan refine SC --candidates C --out-dir OUT",
         exit=0, message="", test=T + "test_refine_writes_the_trajectories_anew"),
    dict(id="refine-no-candidates", input="a candidates.json with no candidate plan",
         how="riskplan refine SC --candidates C --out-dir OUT", exit=3, message="no candidate plan to refine",
         test=T + "test_refine_without_candidates_is_infeasible"),
    dict(id="model-killed-in-commit", input="`model` killed after it removed the old model.json and before it "
         "moved the new one (a half-done commit)", how="riskplan refine SC --model-dir OUT --out-dir R",
         exit=4, message="expected a folder written by 'riskplan model'",
         test=T + "test_a_model_folder_without_its_marker_is_refused"),
] + [
    dict(id=f"sigterm-{cmd}", input=f"SIGTERM to `riskplan {cmd}` while it works",
         how=f"kill PID (riskplan {cmd} ...)", exit=143, message="riskplan: terminated",
         test=T + f"test_sigterm_ends_the_command_cleanly[{cmd}]")
    for cmd in ("map", "model", "sweep", "refine", "simulate", "run")
] + [
    dict(id="sigint-run", input="SIGINT (Ctrl-C) to `riskplan run` while it simulates with 2 workers",
         how="kill -INT PID (riskplan run SC --workers 2)", exit=130, message="riskplan: interrupted",
         test=T + "test_sigint_and_sigterm_to_run_keep_the_store_and_leave_no_worker[INT]"),
    dict(id="sigterm-run-group", input="SIGTERM to the process group of `riskplan run` with 2 local workers",
         how="kill -TERM -PGID (riskplan run SC --workers 2)", exit=143, message="riskplan: terminated",
         test=T + "test_sigint_and_sigterm_to_run_keep_the_store_and_leave_no_worker[TERM]"),
    dict(id="sigterm-run-main", input="SIGTERM to the main process of `riskplan run` with 2 local workers",
         how="kill -TERM PID (riskplan run SC --workers 2)", exit=143, message="riskplan: terminated",
         test=T + "test_sigint_and_sigterm_to_run_keep_the_store_and_leave_no_worker[TERM-main]"),
    dict(id="campaign-sigkill-resume", input="the campaign process and its workers killed (SIGKILL) mid-campaign, "
         "then run again", how="run_campaign(...) after SIGKILL", exit=None, message="",
         test="tests/py/test_executors.py::test_sigkill_then_resume_gives_exactly_the_uninterrupted_campaign"),
    dict(id="run-sigkill-resume", input="`riskplan run` killed (SIGKILL) mid-simulation, then run again",
         how="riskplan run SC --out OUT (twice)", exit=0, message="",
         test="tests/py/test_pipeline.py::test_sigkill_mid_simulation_then_resume"),
    dict(id="dask-worker-killed", input="a Dask worker process killed (SIGKILL) while it runs a batch",
         how="run_campaign(..., DaskExecutor(LocalCluster))", exit=None, message="",
         test="tests/py/test_executors.py::test_a_dask_worker_killed_mid_task_has_its_task_rerun_without_duplicates"),
]
