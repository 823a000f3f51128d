// Keeps walk_test_support a valid library when support/ has no other sources.
