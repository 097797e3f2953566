// CURVE on a socket: the learner's ROUTER as the server, a worker's DEALER as a client (set before bind or
// connect; a DEALER recreated on reconnect needs it again).
#pragma once
#include <string>
#include <zmq.hpp>

#include "curve_keys.h"

namespace fishrl {

// CURVE server under ZAP domain "fishrl": with a domain set, a handshake with no ZAP handler bound fails, so
// the handler must be bound first (libzmq 4.3 has no ZAP_ENFORCE_DOMAIN outside its draft API).
void make_curve_server(zmq::socket_t& router, const CurveKeyPair& learner_key);
// CURVE client of the learner whose public key is given, as the owner of own_key.
void make_curve_client(zmq::socket_t& dealer, const CurveKeyPair& own_key,
                       const std::string& learner_public_z85);

}  // namespace fishrl
