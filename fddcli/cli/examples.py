"""Example command lines of every command: the man pages' EXAMPLES sections and ``--help``'s epilogs."""
from __future__ import annotations


#: one or more real command lines per command, each taken verbatim from README.md or docs/
#: (a test checks that); the man page's EXAMPLES section and ``--help``'s epilog both come from here
EXAMPLES: dict[str, list[str]] = {
    "": ["fdd simulate specs/quadruple_tank.yaml --list",
         "fdd eval --rules specs/motor_winding.yaml data/motor_residuals.csv | tail -1"],
    "check": ["fdd check specs/motor_winding.yaml specs/two_tank_des.yaml"],
    "plant check": ["fdd plant check specs/two_tank.yaml | head -1"],
    "structure show": ["fdd structure show specs/three_tank.yaml | head -16"],
    "structure isolability": ["fdd structure isolability specs/three_tank.yaml",
                              "fdd structure isolability specs/quadruple_tank.yaml --require need.yaml  # exit 1"],
    "structure mso": ["fdd structure mso specs/three_tank.yaml --select | head -1"],
    "structure sensors": ["fdd structure sensors specs/quadruple_tank.yaml --goal isolability"],
    "structure resgen": ["fdd structure resgen specs/three_tank.yaml | tail -6"],
    "simulate": ["fdd simulate specs/quadruple_tank.yaml --list",
                 "fdd -q simulate specs/quadruple_tank.yaml --scenario leak_tank1 --seed 1 -o run.csv"],
    "residuals": ["fdd -q residuals specs/induction_motor.yaml run.csv -o residuals.csv",
                  "fdd residuals specs/three_tank.yaml clog.csv --method structural -o r_clog.csv"],
    "observer train": ["fdd observer train specs/quadruple_tank.yaml normal.csv --epochs 5 -o observer.yaml"],
    "pca fit": ["fdd pca fit normal.csv --columns v1,v2,y1,y2 -o monitor.yaml"],
    "pca show": ["fdd pca show monitor.yaml | head -3", "fdd pca show monitor.yaml --json > variance.json"],
    "detect": ["fdd detect --monitor monitor.yaml run.csv --persist 3 -o stats.csv  # exit 1: the leak"],
    "rules check": ["fdd rules check specs/motor_winding.yaml specs/motor_bearing.yaml", "fdd rules check winding.fis"],
    "rules show": ["fdd rules show specs/motor_winding.yaml --system fdes | head -2"],
    "rules plot": ["fdd rules plot specs/motor_winding.yaml --system fdes -o winding.svg"],
    "rules convert": ["fdd rules convert specs/motor_winding.yaml --system fdes --to fis -o winding.fis",
                      "fdd rules convert winding.fis --to native > winding_rules.txt"],
    "rules tune": ["fdd rules tune mg.fis data/mackey_glass_train.csv --target y --method lse --tune consequents "
                   "-o mg.fll"],
    "eval": ["fdd eval --rules specs/motor_winding.yaml data/motor_residuals.csv | tail -1",
             "fdd eval --rules winding.fis data/motor_residuals.csv --json > outputs.json"],
    "diagnose": ["fdd diagnose --rules specs/motor_diagnoser.yaml res.csv --json > faults.json  # exit 1: winding",
                 "fdd diagnose --rules winding.fis data/motor_residuals.csv -o places.csv  # exit 1: winding",
                 "fdd diagnose r_clog.csv -o d_clog.csv  # exit 1"],
    "diagnoser tune": ["fdd diagnoser tune specs/three_tank.yaml -s clog12=0.5,bias_y2=0.01 --start 100 -k 4,16 -n 5 "
                       "--spacing 1 --cut 0.9 --threshold 0.1 -o three_tank_rules.yaml"],
    "diagnoser build": ["fdd diagnoser build specs/examples/valve_des.yaml --format dot -o valve_diagnoser.dot"],
    "extract kmeans": ["fdd extract kmeans specs/quadruple_tank.yaml --scenarios single:30% --faults a_leak1,a_leak2 "
                       "--centres 4 --restarts 1 --sequence 5 -o tank_rules.yaml"],
    "extract ga": ["fdd extract ga specs/quadruple_tank.yaml --scenarios single:30% --faults a_leak1,a_leak2 --centres 4 "
                   "--restarts 1 --sequence 5 --generations 3 --population 6 -o ga_rules.yaml"],
    "identify": ["fdd identify specs/quadruple_tank.yaml run.csv --window 350:400 --starts 1 --faults a_leak1,a_leak2"],
    "invert": ["fdd -q simulate specs/gas_pipeline.yaml -s single_pipe5 | fdd invert specs/gas_pipeline.yaml -"],
    "des run": ["fdd des run specs/examples/actuator_fdes.yaml data/actuator_events.csv | tee states.csv"],
    "des abstract": ["fdd des abstract specs/two_tank_des.yaml | head -2"],
    "des convert": ["fdd des convert specs/examples/valve_des.yaml -o model.gen"],
    "des dot": ["fdd des dot specs/examples/valve_des.yaml -o valve.dot"],
    "observability": ["fdd observability states.csv --summary"],
    "diagnosability": ["fdd diagnosability model.gen --faults stick",
                       "fdd diagnosability specs/examples/valve_des.yaml --delay",
                       "fdd diagnosability specs/examples/tank_sensor_sites.yaml --site level=ok,high",
                       "fdd diagnosability specs/examples/pump_indicator.yaml --indicator demand",
                       "fdd diagnosability --component specs/examples/modular_belt.yaml "
                       "--component specs/examples/modular_sorter.yaml"],
    "des diagnose": ["fdd des diagnose specs/examples/tank_sensor_sites.yaml run.csv  # exit 1: the clog"],
    "report": ["fdd report motor.csv res.csv faults.json -o report.html",
               "fdd report specs/motor_winding.yaml -o rules.html"],
    "plot": ["fdd plot stats.csv -o plots/"],
    "reproduce": ["fdd reproduce --quick --only examples-4 -o reproduction/"],
    "schema": ["fdd schema diagnose | head -3"],
}


def examples(path: tuple[str, ...]) -> list[str]:
    """The example command lines of the command ``fdd PATH...`` (a group: its own, else its subcommands')."""
    key = " ".join(path)
    if key in EXAMPLES:
        return EXAMPLES[key]
    return [line for k, lines in EXAMPLES.items() if k.startswith(key + " ") for line in lines][:3]


def attach_examples(root) -> None:
    """Give every command of the click tree under ``root`` an ``Examples:`` epilog for ``--help``."""

    def walk(command, path):
        lines = examples(path)
        if lines and not command.epilog:
            # '\b' keeps click from rewrapping the lines
            command.epilog = "\b\nExamples:\n" + "\n".join(f"  {line}" for line in lines)
        for name, sub in getattr(command, "commands", {}).items():
            walk(sub, path + (name,))

    walk(root, ())


__all__ = ["EXAMPLES", "attach_examples", "examples"]
