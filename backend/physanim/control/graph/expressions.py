"""The small expression language of control graphs: parsed by a real grammar (lark, LALR), never eval.

    contact(foot) and time > 0.05        rate(leg) >= 0        not contact(heel_l) or t > 3
    0.5 + cd * (com_x - x(foot_r)) + cv * com_vx              if(com_vx > 0, 1, -1) * 2^-1

Precedence, loosest first: `or`; `and`; `not`; comparisons (< <= > >= == !=, not chained);
+ -; * /; unary -; ^ (right-associative, so -2^2 = -4 and 2^3^2 = 2^9). Every node carries its
column (1-based) and its type, number or truth value, checked here: `time + contact(foot)` or a
condition that is a number is an error with a position, as is a syntax error.

Names are resolved later by the caller (see compile.py): parsing knows only the grammar and which
functions exist with how many arguments.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from physanim import cache

GRAMMAR = r"""
?start: or_
?or_: and_ | or_ "or" and_             -> or_op
?and_: not_ | and_ "and" not_          -> and_op
?not_: comparison | "not" not_         -> not_op
?comparison: sum | sum COMPARE sum     -> compare
?sum: product | sum ADD product        -> arith
?product: unary | product MUL unary    -> arith
?unary: power | SIGN unary             -> negate
?power: atom | atom "^" unary          -> pow_op
?atom: NUMBER                          -> number
     | TRUE                            -> true
     | FALSE                           -> false
     | NAME                            -> name
     | NAME "(" [or_ ("," or_)*] ")"   -> call
     | "(" or_ ")"

COMPARE: "<=" | ">=" | "==" | "!=" | "<" | ">"
ADD: "+" | "-"
SIGN: "+" | "-"
MUL: "*" | "/"
TRUE.2: "true"
FALSE.2: "false"
NAME: /(?!(and|or|not|true|false)\b)[A-Za-z_][A-Za-z_0-9.]*/
NUMBER: /\d+(\.\d*)?([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?/
%ignore /[ \t]+/
"""

Kind = Literal["number", "bool"]

# function name -> (argument count, result type, argument type); "name" arguments are bare names
# (of a joint, contact point or body) that the caller resolves; "bool:num" is if(cond, a, b).
FUNCTIONS: dict[str, tuple[int, Kind, str]] = {
    "abs": (1, "number", "number"), "sqrt": (1, "number", "number"), "exp": (1, "number", "number"),
    "sin": (1, "number", "number"), "cos": (1, "number", "number"), "tan": (1, "number", "number"),
    "asin": (1, "number", "number"), "acos": (1, "number", "number"), "atan": (1, "number", "number"),
    "sign": (1, "number", "number"), "atan2": (2, "number", "number"), "min": (2, "number", "number"),
    "max": (2, "number", "number"), "clip": (3, "number", "number"), "if": (3, "number", "bool:num"),
    # sensors: the argument names a coordinate, contact point or body of the model
    "angle": (1, "number", "coordinate"), "rate": (1, "number", "coordinate"),
    "contact": (1, "bool", "point"), "force": (1, "number", "point"),
    "px": (1, "number", "point"), "height": (1, "number", "point"), "pvx": (1, "number", "point"),
    "x": (1, "number", "body"), "y": (1, "number", "body"), "vx": (1, "number", "body"), "vy": (1, "number", "body"),
    "pitch": (1, "number", "body"), "pitch_rate": (1, "number", "body"),
    # 3D models only: lateral readings (heading frame) and the body's roll and yaw
    "z": (1, "number", "body"), "vz": (1, "number", "body"), "pz": (1, "number", "point"),
    "pvz": (1, "number", "point"), "roll": (1, "number", "body"), "yaw": (1, "number", "body"),
    "roll_rate": (1, "number", "body"), "yaw_rate": (1, "number", "body"),
}


class ExpressionError(ValueError):
    """A syntax or type error at a column (1-based) of the expression."""

    def __init__(self, message: str, column: int):
        super().__init__(f"{message} at column {column}")
        self.column = column


@dataclass(frozen=True)
class Node:
    op: str  # number, bool, name, call, neg, pow, arith (+ - * /), compare, and, or, not
    column: int
    kind: Kind
    value: float | str | None = None  # the number, the name, the function or the operator
    args: tuple[Node, ...] = ()

    def names(self) -> set[str]:
        """Bare names used as values (parameters, sensors such as com_x), not function arguments."""
        own = {str(self.value)} if self.op == "name" else set()
        return own.union(*(a.names() for a in self.args)) if self.args else own


def _expect(node: Node, kind: Kind, what: str) -> Node:
    if node.kind != kind:
        got = "a truth value" if node.kind == "bool" else "a number"
        raise ExpressionError(f"{what} needs {'a number' if kind == 'number' else 'a truth value'}, got {got}",
                              node.column)
    return node


@v_args(inline=True)
class _Build(Transformer):
    def number(self, tok: Token) -> Node:
        return Node("number", tok.column, "number", float(tok))

    def true(self, tok: Token) -> Node:
        return Node("bool", tok.column, "bool", 1.0)

    def false(self, tok: Token) -> Node:
        return Node("bool", tok.column, "bool", 0.0)

    def name(self, tok: Token) -> Node:
        if str(tok) in FUNCTIONS:
            raise ExpressionError(f"{tok} is a function: call it as {tok}(...)", tok.column)
        return Node("name", tok.column, "number", str(tok))

    def call(self, tok: Token, *args: Node | None) -> Node:
        fname, given = str(tok), [a for a in args if a is not None]
        if fname not in FUNCTIONS:
            raise ExpressionError(f"unknown function {fname!r}; known: {', '.join(sorted(FUNCTIONS))}", tok.column)
        count, kind, arg_kind = FUNCTIONS[fname]
        if len(given) != count:
            raise ExpressionError(f"{fname}() takes {count} argument{'s' if count > 1 else ''}, got {len(given)}",
                                  tok.column)
        if arg_kind in ("coordinate", "point", "body"):
            if given[0].op != "name":
                raise ExpressionError(f"{fname}() takes the name of a {arg_kind}", given[0].column)
            return Node("call", tok.column, kind, fname, (Node("ref", given[0].column, "number", given[0].value),))
        if arg_kind == "bool:num":
            _expect(given[0], "bool", "the condition of if()")
            given[1:] = [_expect(a, "number", "if()") for a in given[1:]]
        else:
            given = [_expect(a, "number", f"{fname}()") for a in given]
        return Node("call", tok.column, kind, fname, tuple(given))

    def negate(self, sign: Token, a: Node) -> Node:
        _expect(a, "number", f"unary {sign}")
        return a if str(sign) == "+" else Node("neg", sign.column, "number", None, (a,))

    def pow_op(self, a: Node, b: Node) -> Node:
        return Node("pow", a.column, "number", "^", (_expect(a, "number", "^"), _expect(b, "number", "^")))

    def arith(self, a: Node, op: Token, b: Node) -> Node:
        return Node("arith", a.column, "number", str(op), (_expect(a, "number", op), _expect(b, "number", op)))

    def compare(self, a: Node, op: Token, b: Node) -> Node:
        return Node("compare", a.column, "bool", str(op), (_expect(a, "number", op), _expect(b, "number", op)))

    def and_op(self, a: Node, b: Node) -> Node:
        return Node("and", a.column, "bool", "and", (_expect(a, "bool", "and"), _expect(b, "bool", "and")))

    def or_op(self, a: Node, b: Node) -> Node:
        return Node("or", a.column, "bool", "or", (_expect(a, "bool", "or"), _expect(b, "bool", "or")))

    def not_op(self, a: Node) -> Node:
        return Node("not", a.column, "bool", "not", (_expect(a, "bool", "not"),))


@cache.cached("control.graph.parser", size=1)
def _parser() -> Lark:
    return Lark(GRAMMAR, parser="lalr", maybe_placeholders=True)


def _describe(error: UnexpectedInput, text: str) -> ExpressionError:
    if isinstance(error, UnexpectedEOF) or (isinstance(error, UnexpectedToken) and error.token.type == "$END"):
        return ExpressionError("unexpected end of expression", len(text.rstrip()) + 1)
    if isinstance(error, UnexpectedToken):
        return ExpressionError(f"unexpected token {str(error.token)!r}", error.column)
    if isinstance(error, UnexpectedCharacters):
        return ExpressionError(f"unexpected character {text[error.pos_in_stream]!r}", error.column)
    return ExpressionError("cannot parse the expression", getattr(error, "column", 1) or 1)


@cache.cached("control.graph.expressions", size=4096)
def parse(text: str) -> Node:
    """The typed syntax tree of an expression; ExpressionError (a ValueError) with the column otherwise."""
    if not text.strip():
        raise ExpressionError("empty expression", 1)
    if "\n" in text:
        raise ExpressionError("an expression is one line", text.index("\n") + 1)
    try:
        tree = _parser().parse(text)
        return _Build().transform(tree)
    except UnexpectedInput as error:
        raise _describe(error, text) from None
    except RecursionError:  # the tree is built recursively: ~500 nested unary minuses exhaust Python's stack
        raise ExpressionError("the expression nests too deeply", 1) from None
    except VisitError as error:
        if isinstance(error.orig_exc, ExpressionError):
            raise error.orig_exc from None
        raise


def parse_condition(text: str) -> Node:
    """An expression that must be true or false."""
    return _expect(parse(text), "bool", "a condition")


def parse_number(text: str) -> Node:
    """An expression that must be a number."""
    return _expect(parse(text), "number", "this value")
