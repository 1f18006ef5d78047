"""bench/run_all.py's sections, a module each: `run(ctx: Run) -> dict` measures one group of
figures, prints its rows into ctx.table as they come, and returns its results under the keys of
run_all's JSON (what bench/write_figures.py reads)."""
