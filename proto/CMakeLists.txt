# The generated headeye.v1 library (see issue 3).
