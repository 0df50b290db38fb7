# headeye-server (see issue 3).
