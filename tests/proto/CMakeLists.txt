# The wire layer (proto <-> model conversions, status mapping) and the
# proto's lint.
headeye_test(headeye_wire_test LABEL proto SOURCES wire_test.cc LIBS headeye::wire)
# The hand-written frame encoder against headeye.v1's descriptor.
headeye_test(headeye_frame_encoder_test LABEL proto
  SOURCES frame_encoder_test.cc LIBS headeye::wire)

# The proto passes buf lint (STANDARD and COMMENTS, minus the three rules
# the contract's names break; see proto/buf.yaml).
add_test(NAME proto.buf_lint
  COMMAND ${PROJECT_SOURCE_DIR}/tools/node_modules/.bin/buf lint
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/proto)
set_tests_properties(proto.buf_lint PROPERTIES LABELS proto TIMEOUT 120)
headeye_test(headeye_strict_json_test LABEL proto SOURCES strict_json_test.cc LIBS headeye::strict_json)
# The Live RPC's wire: the LiveOutput encoder against protobuf's bytes.
headeye_test(headeye_live_wire_test LABEL proto SOURCES live_wire_test.cc
  LIBS headeye::wire)
