"""Worked examples that the tests run: ``marine_vessel.run(plot=False)`` (the framework on another
system) and ``random_search.train(...)`` (a linear policy trained on the Gymnasium environments)."""
