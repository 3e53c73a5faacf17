"""The command line's wording (riskplan.cli): options renamed to one name per setting, and the
library's messages reworded to name the option (or scenario key) to change, with the user input
they echo shortened."""

import argparse
import re
from typing import Dict, List, Tuple

from riskplan.scenario.errors import MAX_ECHO, shorten

#: Options renamed to the C++ names (one name per setting): the old spelling gets a usage error
#: that says the new one.
RENAMED = {"--time-limit": "--time-limit-s", "--incumbent-time-limit": "--incumbent-time-limit-s",
           "--memory-limit": "--memory-limit-gib", "--horizon": "--rollout-horizon",
           "--likely-ratio": "--replan-likely-ratio", "--no-relevance": "--no-relevance-analysis"}
#: Options renamed in one subcommand so that a name means one thing everywhere: ``--seed`` is the
#: experiment seed (solve's rollouts, simulate, calibrate, run); the other seeds have their own names.
RENAMED_IN = {"sweep": {"--seed": "--gamma-seed"}, "map": {"--seed": "--sonar-seed"},
              "model": {"--seed": "--sonar-seed"}}
_SEED_WHY = {"--gamma-seed": "the seed of the gamma samples", "--sonar-seed": "the seed of the sonar noise"}


def _renamed(argv: List[str], commands: Dict[str, argparse.ArgumentParser]):
    """(parser, message) for the first renamed option on the command line, else None: the old names
    of every subcommand (RENAMED) and those of one subcommand (RENAMED_IN)."""
    command = next((arg for arg in argv if not arg.startswith("-")), None)
    local = RENAMED_IN.get(command, {})
    for arg in argv:
        if arg == "--":
            return None
        name = arg.split("=", 1)[0]
        if name in RENAMED:
            return None, f"{name} is now {RENAMED[name]} (options take the names of the C++ settings, unit included)"
        if name in local:
            new = local[name]
            return commands[command], (f"{name} is now {new}, {_SEED_WHY[new]} (--seed is the experiment seed, of "
                                       "solve's rollouts, simulate, calibrate and run)")
    return None


#: Library messages worded with C++ or Python names, as (regular expression, the command line's
#: words), applied in order: the advice names the option to change.
_CLI_WORDS: Tuple[Tuple["re.Pattern", str], ...] = tuple((re.compile(p), w) for p, w in (
    (r"\(state_limit = (\d+)\)", r"(--state-limit \1)"),
    (r"raise state_limit, or use heuristic search \(search\(\)\) which", "raise --state-limit, or use --method search, "
     "which"),
    (r"raise (SearchOptions\.)?state_limit", "raise --state-limit"),
    (r"raise the expansion limit", "raise --expansion-limit"),
    (r"raise the time limit \(GroundOptions\.time_limit_s, or the search time limit that the planner passes on\)",
     "raise --time-limit-s"),
    (r"raise the time limit \(ParseOptions\.time_limit_s, or the grounding or search time limit that the planner "
     r"passes on\)", "raise --time-limit-s"),
    (r"raise the time limit", "raise --time-limit-s"),
    (r"raise the memory limit \(GroundOptions\.memory_limit_bytes, 0 for none\)", "raise --memory-limit-gib (0: none)"),
    (r"\(ParseOptions\.max_file_bytes, 0 for none\)", "(--max-file-bytes, 0: none)"),
    (r"raise the ground action limit \(GroundOptions\.max_ground_actions, 0 for none\)",
     "raise --max-ground-actions (0: none)"),
    (r"(search: )?SolveOptions\.dead_ends = MaxProb", "--dead-ends maxprob"),
    (r"use build_explicit\(\) and solve\(\), or Penalty mode", "use --method explicit, or --dead-ends penalty"),
    (r"\bincumbent_time_limit_s\b", "--incumbent-time-limit-s"),
    (r"\(dead_end_penalty\)", "(raise --dead-end-penalty)"),
    (r"(?<![-.\w])time_limit_s\b", "--time-limit-s"),
))
#: Then, for the commands that read a scenario (which have none of those options): the PPDDL
#: commands that do.
_SCENARIO_WORDS: Tuple[Tuple["re.Pattern", str], ...] = tuple((re.compile(p), w) for p, w in (
    (r"\(--state-limit (\d+)\)", r"(a state limit of \1)"),
    (r"raise --state-limit, or use --method search,", "sweep the model's PPDDL files with 'riskplan sweep "
     "--state-limit N' or '--method search',"),
))
_SCENARIO_COMMANDS = ("map", "model", "refine", "simulate", "calibrate", "run", "report")


#: Longest error message printed (its start and end); the user input in it is cut first.
MAX_MESSAGE = 4000
_LONG_WORD = re.compile(r"\S{%d,}" % (MAX_ECHO + 1))


def _short(message: str) -> str:
    """``message`` with every run of more than MAX_ECHO non-blank characters (a name, a path or a
    value it echoes) cut to MAX_ECHO, undecodable bytes of file names shown as U+FFFD, and the
    whole at most MAX_MESSAGE characters."""
    message = _LONG_WORD.sub(lambda m: shorten(m.group()), message)
    return shorten(message, MAX_MESSAGE)


def _cli_message(message: str, command: str) -> str:
    """``message`` (of the library) with the C++ or Python names it uses replaced by the command
    line's option (for the PPDDL commands) or the scenario's key (for the scenario commands), and
    the user input it echoes shortened (:func:`_short`)."""
    from riskplan._options import scenario_keys

    message = scenario_keys(_short(message))
    for pattern, words in _CLI_WORDS:
        message = pattern.sub(words, message)
    if command in _SCENARIO_COMMANDS:
        for pattern, words in _SCENARIO_WORDS:
            message = pattern.sub(words, message)
    return message
