#include "sim/simgrid/compositing_actor.hpp"

#include "sim/model/round_driver.hpp"
#include "sim/simgrid/s4u_transport.hpp"

namespace sortlast::sim {

void CompositingActor::operator()() {
  S4uTransport transport(rank_, schedule_.processors(), speed_, origin_, protocol_, noise_);
  run_rounds(rank_, schedule_, work_, costs_, transport, timeline_);
}

} // namespace sortlast::sim
