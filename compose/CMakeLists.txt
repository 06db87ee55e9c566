# The composition module: a navigation method (planner, controller, sensor damage, filter) as
# one MethodSpec, its runs on every scene source, their scores and summaries, and the studies
# built from them. No pictures and no databases: those are bench's, so that the Python module
# links neither cairo nor SQLite.
file(GLOB HYBRIDNAV_COMPOSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(compose
  SOURCES ${HYBRIDNAV_COMPOSE_SOURCES}
  PUBLIC_DEPS hybridnav::world hybridnav::planning hybridnav::learning
  PRIVATE_DEPS OpenSSL::Crypto)
