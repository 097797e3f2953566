#include "curve_socket.h"

namespace fishrl {

void make_curve_server(zmq::socket_t& router, const CurveKeyPair& learner_key) {
  router.set(zmq::sockopt::zap_domain, "fishrl");
  router.set(zmq::sockopt::curve_server, 1);
  router.set(zmq::sockopt::curve_secretkey, learner_key.secret_z85);
}

void make_curve_client(zmq::socket_t& dealer, const CurveKeyPair& own_key,
                       const std::string& learner_public_z85) {
  dealer.set(zmq::sockopt::curve_serverkey, learner_public_z85);
  dealer.set(zmq::sockopt::curve_publickey, own_key.public_z85);
  dealer.set(zmq::sockopt::curve_secretkey, own_key.secret_z85);
}

}  // namespace fishrl
