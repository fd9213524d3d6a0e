"""Predicted motions as data: arrays, metadata, files."""

from predyn.solution.solution import (
    SOLUTION_FILE,
    SUMMARY_FILE,
    Solution,
    copy_solution,
    read_summary,
    with_earlier,
)

__all__ = ["SOLUTION_FILE", "SUMMARY_FILE", "Solution", "copy_solution", "read_summary",
           "with_earlier"]
