# The client library and the headeye CLI: the CLI binary end to end
# (--local), and against a real server (remote mode, resume).
headeye_test(headeye_client_test LABEL client SOURCES client_test.cc
  LIBS headeye::client headeye_server headeye::wire)
headeye_test(headeye_cli_test LABEL client SOURCES cli_test.cc)
headeye_test(headeye_cli_remote_test LABEL client SOURCES cli_remote_test.cc
  LIBS headeye::wire)
# Resume against a server that is down at the start, killed mid-stream, or
# killed 20 times at random points: every case is a ctest test of its own
# (client.ServerDownAtStartTest/..., client.RandomKillsTest/...), so that
# `ctest -j2 -R 'ServerDown|RandomKills'` runs them side by side.
headeye_test(headeye_cli_resume_test LABEL client SOURCES cli_resume_test.cc
  TIMEOUT 120)
# Client::SynthesizeScript: local, remote over the real binary, resume
# across a server kill and restart.
headeye_test(headeye_script_client_test LABEL client
  SOURCES script_client_test.cc LIBS headeye::client)
headeye_test(headeye_cli_script_test LABEL client SOURCES cli_script_test.cc
  LIBS headeye::wire)
# `headeye script` with points and paths (the two examples).
headeye_test(headeye_cli_space_test LABEL client SOURCES cli_space_test.cc
  LIBS headeye::wire)
# --model (a file locally, a name remotely), `headeye models`.
headeye_test(headeye_cli_models_test LABEL client SOURCES cli_models_test.cc
  LIBS headeye::model_file)
# calibrate and simulate-recordings through the binaries, to a served model.
if(HEADEYE_BUILD_CALIBRATION)
  headeye_test(headeye_cli_calibrate_test LABEL client
    SOURCES cli_calibrate_test.cc LIBS headeye::model_file TIMEOUT 600)
endif()
# `headeye behave`: --expand is the library's script, the frames those of
# the script in every format, locally and through a server, bad requests
# named by path, the plot's turn marks.
headeye_test(headeye_cli_behave_test LABEL client SOURCES cli_behave_test.cc
  LIBS headeye_behaviour_wire headeye::strict_json)
# `headeye live`: local = remote = the scripts, JSONL and --out DIR, errors.
headeye_test(headeye_cli_live_test LABEL client SOURCES cli_live_test.cc)
