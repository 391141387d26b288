pytest_plugins = ["pytester"]


def test_tree_files_are_collected_and_run(pytester):
    pytester.makefile(".tree", ok="tree:\n  wait: {seconds: 0.2}\nseeds: [0, 1]\n"
                      "expect:\n  - status: success\n",
                      bad="tree:\n  wait: {seconds: 0.5}\nexpect:\n  - sim_time_below: 0.2\n",
                      helper="tree:\n  wait: {seconds: 0.1}\n")
    result = pytester.runpytest("-p", "no:cacheprovider", "-q")
    result.assert_outcomes(passed=2, failed=1)
    result.stdout.fnmatch_lines(["*mission bad (seed 0) failed*expectation not met*",
                                 "*flexbt replay*"])


def test_seeds_option(pytester):
    pytester.makefile(".tree", ok="tree:\n  wait: {seconds: 0.2}\nexpect:\n  - status: success\n")
    result = pytester.runpytest("-p", "no:cacheprovider", "-q", "--flexbt-seeds", "0..2")
    result.assert_outcomes(passed=3)
