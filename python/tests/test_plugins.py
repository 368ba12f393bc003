"""throwkit.plugins() is the listing `throwkit plugins --json` prints (one library function)."""
import throwkit
from conftest import cli_json


def test_plugins_match_cli():
    code, j = cli_json("plugins", "--json")
    assert code == 0
    listed = throwkit.plugins()
    # Python flight models registered by other tests in this process are listed only here.
    mine = [p for p in listed if not p["library"].startswith("python:")]
    assert all(p["kind"] == "flight" for p in listed if p not in mine)
    assert mine == j["plugins"]
    aliases = {p["alias"] for p in mine}
    assert {"flight/gravity", "effector/finger"} <= aliases
    flight = next(p for p in mine if p["alias"] == "flight/gravity")
    assert flight["kind"] == "flight" and flight["capabilities"]["closed_form"] is True
