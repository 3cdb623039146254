"""pytest helpers: a failing check fails the test with what a reader needs to find the fault."""
from . import check


def assert_consistent(scheme, claims, **kwargs):
    """mfverify.check(scheme, claims, **kwargs); raises AssertionError when any check fails or
    errs, naming per failure the scheme, dimension, particle class and derivative with the check's
    message (which names the worst particle). Returns the Result otherwise."""
    result = check(scheme, claims, **kwargs)
    if result.passed:
        return result
    lines = []
    for f in result.failures[:20]:
        where = " ".join(str(x) for x in (f["scheme"], f"{f['dimension']}D" if f["dimension"] else "", f["case"], f["kernel"],
                                          f["class"], f["derivative"]) if x)
        lines.append(f"  {f['status']}: {where}: {f['message']}")
    more = len(result.failures) - len(lines)
    if more > 0:
        lines.append(f"  ... and {more} more")
    c = result.counts
    raise AssertionError(f"{len(result.failures)} of {len(result.checks)} checks failed "
                         f"({c['pass']} pass, {c['fail']} fail, {c['error']} error, {c['skipped']} skipped):\n" + "\n".join(lines))
