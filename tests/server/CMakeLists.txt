# headeye-server: the server library in-process, and the real binary over
# the wire on free loopback ports (errors, resume, cancel, deadline, health,
# reflection, SIGTERM).
headeye_test(headeye_in_process_test LABEL server SOURCES in_process_test.cc
  LIBS headeye_server headeye::client headeye::wire headeye_health_proto)
headeye_test(headeye_service_test LABEL server SOURCES service_test.cc
  LIBS headeye::wire headeye_health_proto
  DEFINES "HEADEYE_BUF_PATH=\"${PROJECT_SOURCE_DIR}/tools/node_modules/.bin/buf\"")
headeye_test(headeye_shutdown_test LABEL server SOURCES shutdown_test.cc
  LIBS headeye::wire headeye_health_proto)
headeye_test(headeye_server_options_test LABEL server SOURCES server_options_test.cc
  LIBS headeye_server)

# Production hardening on the real binary: limits, TLS and reflection,
# the Prometheus endpoint, log lines (docs/reliability.md).
foreach(suite limits tls metrics logs)
  headeye_test(headeye_${suite}_test LABEL server SOURCES ${suite}_test.cc
    LIBS headeye_server headeye::wire headeye_health_proto)
endforeach()

# SynthesizeScript on the real binary: the error table, frames equal to the
# model's for any chunking, one target equal to Synthesize, bounded memory.
headeye_test(headeye_script_service_test LABEL server
  SOURCES script_service_test.cc
  LIBS headeye_server headeye::wire headeye_health_proto)
# Targets in space over the wire: the error rows of points, paths and the
# rig; frames with points and paths equal to the model's.
headeye_test(headeye_space_service_test LABEL server
  SOURCES space_service_test.cc
  LIBS headeye_server headeye::wire headeye_health_proto)
# Hostile load: a client's share of the call slots, the stall timeout.
headeye_test(headeye_fair_share_test LABEL server SOURCES fair_share_test.cc
  LIBS headeye_server headeye::wire)
# --model NAME=FILE: start-up errors, models served by name, ListModels.
headeye_test(headeye_models_test LABEL server SOURCES models_test.cc
  LIBS headeye::client headeye::wire headeye::model_file)
# Hostile load on the real binary: forged and flooding log lines; descriptor
# floods, the drain window, certificate rotation; the memory quota.
foreach(suite logs server quota)
  headeye_test(headeye_hostile_${suite}_test LABEL server
    SOURCES hostile_${suite}_test.cc
    LIBS headeye_server headeye::wire headeye_health_proto)
endforeach()
# ExpandBehaviour and SynthesizeBehaviour on the real binary: the error
# table over the wire, the library's script, and SynthesizeBehaviour equal
# to SynthesizeScript of the expansion chunk for chunk.
headeye_test(headeye_behaviour_service_test LABEL server
  SOURCES behaviour_service_test.cc
  LIBS headeye_behaviour_wire headeye_health_proto)
# Live sessions on the real binary: remote = local = SynthesizeScript, the
# error rows, flow control, 10,000 characters, SIGTERM and rebuilding.
headeye_test(headeye_live_service_test LABEL server
  SOURCES live_service_test.cc
  LIBS headeye_server headeye::client headeye::wire headeye_health_proto)
