//! Which Python a program may use, as the interpreters were found to run it. The probes
//! below are small programs, one per construct or module; a test
//! (tests/python_support.rs) runs each in Monty and in CPython inside the sandbox and
//! keeps prompts/python_support.json equal to what they did. The prompts and the README
//! are written from that file, so what they promise is what was measured.

use serde::{Deserialize, Serialize};

use crate::sandbox::interpreters::PythonChoice;

/// A construct and a program that uses it (on the smoke task's scene).
pub struct Probe {
    pub feature: &'static str,
    pub code: &'static str,
}

/// The constructs LLM-written programs use, in the order the prompts list them.
pub const CONSTRUCTS: &[Probe] = &[
    Probe {
        feature: "functions, lambdas, closures and decorators",
        code: "def deco(f):\n    return lambda *a: f(*a)\n\n@deco\ndef add(a, b):\n    return a + b\n\nassert add(1, 2) == 3\n",
    },
    Probe {
        feature: "simple classes",
        code: "class P:\n    def __init__(self, x):\n        self.x = x\n\n    def double(self):\n        return 2 * self.x\n\nassert P(2).double() == 4\n",
    },
    Probe {
        feature: "class inheritance and super()",
        code: "class A:\n    def __init__(self):\n        self.n = 1\n\nclass B(A):\n    def __init__(self):\n        super().__init__()\n\nassert B().n == 1\n",
    },
    Probe {
        feature: "custom exception classes",
        code: "class PlacementError(Exception):\n    pass\n\ntry:\n    raise PlacementError('x')\nexcept PlacementError:\n    pass\n",
    },
    Probe {
        feature: "@property, @staticmethod, @classmethod",
        code: "class P:\n    @staticmethod\n    def one():\n        return 1\n\nassert P.one() == 1\n",
    },
    Probe {
        feature: "dataclasses",
        code: "from dataclasses import dataclass, field\n\n@dataclass\nclass P:\n    x: float = 0.0\n    tags: list = field(default_factory=list)\n\nassert P(1.0).x == 1.0\n",
    },
    Probe {
        feature: "generators (yield, yield from)",
        code: "def steps():\n    yield 1\n    yield from [2, 3]\n\nassert list(steps()) == [1, 2, 3]\n",
    },
    Probe {
        feature: "generator expressions and comprehensions",
        code: "assert sum(i * i for i in range(4)) == 14\nassert {i: i for i in range(2)} == {0: 0, 1: 1}\n",
    },
    Probe { feature: "del", code: "x = 1\nd = {'a': 1}\ndel d['a']\ndel x\n" },
    Probe {
        feature: "match",
        code: "match (1, 'a'):\n    case (1, name):\n        assert name == 'a'\n    case _:\n        raise AssertionError\n",
    },
    Probe {
        feature: "%-formatting, str.format and f-strings",
        code: "assert 'brick_%d' % 3 == '{}_{}'.format('brick', 3) == f'brick_{3}'\n",
    },
    Probe {
        feature: "type hints",
        code: "from typing import Optional\n\ndef f(p: list[float], n: Optional[int] = None) -> float:\n    return p[0]\n\nassert f([1.0]) == 1.0\n",
    },
    Probe {
        feature: "typing aliases used as values (Pose = List[float])",
        code: "from typing import List\nPose = List[float]\n",
    },
    Probe {
        feature: "global and nonlocal",
        code: "n = 0\n\ndef bump():\n    global n\n    n += 1\n\nbump()\nassert n == 1\n",
    },
    Probe {
        feature: "collections.namedtuple",
        code: "from collections import namedtuple\nPose = namedtuple('Pose', 'x y z')\nassert Pose(1, 2, 3)._replace(z=0) == (1, 2, 0)\n",
    },
    Probe {
        feature: "typing.NamedTuple",
        code: "from typing import NamedTuple\nPose = NamedTuple('Pose', [('x', float), ('y', float)])\nassert Pose(1.0, 2.0).y == 2.0\n",
    },
    Probe { feature: "star-unpacking", code: "x, y, *rest = [1, 2, 3, 4]\nassert [*rest, *[5]] == [3, 4, 5]\n" },
    Probe {
        feature: "try/except/else/finally",
        code: "try:\n    x = 1\nexcept ValueError:\n    x = 2\nelse:\n    x += 1\nfinally:\n    x += 1\nassert x == 3\n",
    },
    Probe {
        feature: "with and contextlib.contextmanager",
        code: "import contextlib\n\n@contextlib.contextmanager\ndef step():\n    yield 1\n\nwith step() as s:\n    assert s == 1\n",
    },
    Probe { feature: "the walrus operator", code: "if (n := 3) > 2:\n    assert n == 3\n" },
    Probe {
        feature: "robot calls inside map() and sorted(key=...)",
        code: "names = sorted(['brick_2', 'brick_1'], key=lambda n: get_pick_position(n)[0])\nassert len(list(map(get_pick_position, names))) == 2\n",
    },
    Probe { feature: "from module import *", code: "from math import *\nassert sqrt(4) == 2\n" },
];

/// The standard library modules a program may want, probed with `import`.
pub const MODULES: &[&str] = &[
    "abc",
    "base64",
    "bisect",
    "collections",
    "contextlib",
    "copy",
    "csv",
    "dataclasses",
    "datetime",
    "decimal",
    "enum",
    "fractions",
    "functools",
    "hashlib",
    "heapq",
    "itertools",
    "json",
    "logging",
    "math",
    "operator",
    "random",
    "re",
    "statistics",
    "string",
    "struct",
    "textwrap",
    "time",
    "tomllib",
    "typing",
    "unicodedata",
];

/// What one interpreter was found to run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InterpreterSupport {
    /// `sys.version_info[:3]` inside the sandbox, as "3.14.0".
    pub python_version: String,
    pub constructs: Vec<String>,
    pub lacks_constructs: Vec<String>,
    pub modules: Vec<String>,
    pub lacks_modules: Vec<String>,
}

/// What both interpreters were found to run (prompts/python_support.json).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Support {
    pub monty: InterpreterSupport,
    pub cpython: InterpreterSupport,
}

const RECORDED: &str = include_str!("../../../prompts/python_support.json");

/// The support recorded by the last run of the probes.
pub fn recorded() -> Support {
    // The file is ours and checked by a test; an unreadable one leaves the lists empty.
    serde_json::from_str(RECORDED).unwrap_or_default()
}

/// Where Python leaves an order unspecified, the two interpreters differ: what a program
/// must not rely on, said in the prompts and the README alike.
pub const UNORDERED: &str = "Iterating a set (or a frozenset) gives an order Monty and CPython do not share: \
                             sort it, or keep a list, where the order matters.";

/// What else the README says of the two interpreters' differences: what the robot
/// functions take from each, and where a report's line can differ.
pub const README_NOTES: &str = "Monty evaluates a generator expression, and what `map()`, `filter()`, `zip()`, \
                                `enumerate()` and `reversed()` return, to a list (CPython to an iterator, which \
                                a second pass finds empty); a robot function takes each of them where it takes \
                                a list, under both interpreters, and takes no set, dict, string, range or other \
                                iterator under either. Under Monty an exception that passes an `except` clause \
                                of another type is reported at a line of that clause, not where it was raised (a \
                                refused robot call is reported at its own line under both).";

/// The paragraph of the system prompt that says which Python is accepted.
pub fn prompt_text(choice: PythonChoice) -> String {
    let support = recorded();
    let denied = "Files, the environment, the network and processes are not available (PermissionError); \
                  `time` and `datetime` read the simulated clock and `time.sleep` returns at once.";
    let denied = format!("{denied} {UNORDERED}");
    match choice {
        PythonChoice::Monty => {
            let monty = &support.monty;
            format!(
                "The program runs in Monty, a Python {} interpreter. It supports: {}. It does not support: {}. \
                 Importable modules: {}. {denied}",
                monty.python_version,
                monty.constructs.join("; "),
                monty.lacks_constructs.join("; "),
                monty.modules.join(", ")
            )
        }
        PythonChoice::Cpython | PythonChoice::Auto => {
            let cpython = &support.cpython;
            format!(
                "The program runs in Python {} with all of the language. Importable modules: {}. {denied}",
                cpython.python_version,
                cpython.modules.join(", ")
            )
        }
    }
}

/// The README's section on the Python programs may use: a table per interpreter.
pub fn readme_section() -> String {
    let support = recorded();
    let yes_no = |list: &[String], item: &str| if list.iter().any(|x| x == item) { "yes" } else { "no" };
    let mut text = String::from("| construct | Monty | CPython |\n|---|---|---|\n");
    for probe in CONSTRUCTS {
        text.push_str(&format!(
            "| {} | {} | {} |\n",
            probe.feature,
            yes_no(&support.monty.constructs, probe.feature),
            yes_no(&support.cpython.constructs, probe.feature)
        ));
    }
    let lacks = |list: &[String]| if list.is_empty() { "none".to_owned() } else { list.join(", ") };
    text.push_str(&format!(
        "\nOf the modules probed, Monty (Python {}) lacks {}; CPython (Python {}) lacks {}.\n",
        support.monty.python_version,
        lacks(&support.monty.lacks_modules),
        support.cpython.python_version,
        lacks(&support.cpython.lacks_modules)
    ));
    text.push_str(&format!("\n{UNORDERED}\n\n{README_NOTES}\n"));
    text
}
