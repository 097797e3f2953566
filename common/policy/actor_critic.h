// The actor-critic module (LibTorch): one definition for the learner (training) and the worker (inference).
// Include only from TUs that already pay for <torch/torch.h>; daemons use policy_runtime.h instead.
//
// Input: a window of the last K raw observations, oldest first and LEFT-aligned: obs_seq[n, 0..len-1] are the
// episode's last len observations (obs_seq[n, len-1] is the current one), positions len..K-1 are padding (any
// finite value; they are zeroed after normalisation and never reach the output). K = 1 for the MLP.
//
// Observation normalisation lives in the module as buffers (obs_mean, obs_var, obs_count) so it ships with
// the weights: o_n = clamp((o - mean) / sqrt(var + 1e-8), -obs_clip, obs_clip). The learner sets the buffers.
//
// Transformer ("banded"): o_n -> Linear(D, d_model) -> `layers` x post-LN self-attention layers (ReLU
// feed-forward, dropout 0) whose attention is causal and BANDED: token t attends to tokens t-K+1..t only,
// with a learned bias b[layer][head][t - s] added to the score of key s (relative positions,
// ALiBi-initialised; no absolute position input). The function is translation-invariant in time, so ONE pass
// over a sequence of observations gives every token's output, and a worker acting step by step keeps, per
// layer, the keys and values of the last K-1 tokens (KvCache): O(K) per step. Stacking L layers widens what
// an output depends on to the last R = L (K-1) + 1 observations (receptive_field): a sequence must start at
// the episode start or R-1 tokens before the first output that is used. Right padding needs no mask: padded
// tokens come after every real one.
//
// Policy: Gaussian over a pre-squash variable u with state-independent log-std; the applied action is
//   a = mid + half * tanh(u)          (TANH, log-prob includes -sum log(half * (1 - tanh(u)^2)))
//   a = mid + half * clamp(u, -1, 1)  (CLIP, log-prob is that of the unclipped u, as CleanRL/baselines)
// with mid = (high + low) / 2 and half = (high - low) / 2. Frames store u (raw_action) so that the learner
// recomputes exactly the worker's log-prob.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl::policy {

struct PolicyOut {
  torch::Tensor mean;   // [N, A] mean of u
  torch::Tensor value;  // [N]
};

// Per layer, the keys and values [N, heads, C, d_model/heads] of the last C <= K-1 tokens before the next
// one.
struct KvCache {
  std::vector<torch::Tensor> k, v;
  bool empty() const { return k.empty(); }
};

// One post-LN encoder layer with banded causal attention and a relative-position bias (see above):
//   h = LN1(x + W_o softmax(q k^T / sqrt(d_h) + bias) v),  out = LN2(h + W_2 relu(W_1 h)).
class BandedLayerImpl : public torch::nn::Module {
 public:
  BandedLayerImpl(int d_model, int heads, int feedforward, int band);
  // x [N, T, d]: T new tokens after the C cached ones (past_k/past_v [N, H, C, d_h], undefined for C = 0).
  // Returns [N, T, d]; the keys/values of all C + T tokens in *k_all, *v_all.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& past_k, const torch::Tensor& past_v,
                        torch::Tensor* k_all, torch::Tensor* v_all);
  torch::nn::Linear qkv{nullptr}, out{nullptr}, ff1{nullptr}, ff2{nullptr};
  torch::nn::LayerNorm ln1{nullptr}, ln2{nullptr};
  torch::Tensor rel_bias;  // parameter [H, band]: bias of a key `offset` tokens before the query

 private:
  int heads_, band_;
};
TORCH_MODULE(BandedLayer);

// A trunk maps observations to a feature vector: MLP (current observation only) or banded transformer.
class TrunkImpl : public torch::nn::Module {
 public:
  TrunkImpl(const PolicyConfig& cfg, int obs_dim);
  // x_n: normalised, padding zeroed [N, S, D]; lengths [N] int64. Returns the features of token lengths-1,
  // [N, features()]. (The transformer's window is any sequence; the MLP reads the one token.)
  torch::Tensor forward(const torch::Tensor& x_n, const torch::Tensor& lengths);
  // Transformer only: features of every token of the sequences x_n [N, S, D] -> [N, S, d_model]; with
  // `cache`, the keys/values of the last K-1 tokens of each layer are left in it (to continue step by step).
  torch::Tensor forward_sequence(const torch::Tensor& x_n, KvCache* cache = nullptr);
  // Transformer only: one new token x_n [N, 1, D] after the ones in `cache` (updated). Returns [N, d_model].
  torch::Tensor step(const torch::Tensor& x_n, KvCache& cache);
  int features() const { return features_; }
  bool transformer() const { return transformer_; }

 private:
  torch::Tensor run(torch::Tensor h, KvCache* in, KvCache* out);
  bool transformer_;
  int features_;
  int band_;
  torch::nn::Sequential mlp_{nullptr};
  torch::nn::Linear embed_{nullptr};
  std::vector<BandedLayer> layers_;
};
TORCH_MODULE(Trunk);

class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(const PolicyConfig& cfg, int obs_dim, int act_dim, std::vector<float> low,
                  std::vector<float> high);

  // Observations an output depends on (R = layers (K-1) + 1 for the transformer, 1 for the MLP): the
  // window forward() needs, and (minus 1) the history a fragment cut mid-episode must carry.
  int context() const { return context_; }
  bool transformer() const { return actor->transformer(); }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  const std::string& architecture() const { return architecture_; }

  // Output at token lengths-1 of each window/sequence obs_seq [N, S, D] (raw observations, left-aligned).
  PolicyOut forward(const torch::Tensor& obs_seq, const torch::Tensor& lengths);
  // Transformer: outputs at every token of obs_seq [N, S, D] (mean [N, S, A], value [N, S]); one pass.
  PolicyOut forward_sequence(const torch::Tensor& obs_seq, const torch::Tensor& lengths);
  // Transformer, acting: one raw observation [D] after the ones seen through `actor_cache`/`critic_cache`.
  PolicyOut step(const torch::Tensor& obs, KvCache& actor_cache, KvCache& critic_cache);
  // Transformer: rebuilds both caches from the raw observations obs_seq [1, S, D] (S <= context(); the
  // episode's last S), as if they had been stepped through with the current weights.
  void prime(const torch::Tensor& obs_seq, KvCache& actor_cache, KvCache& critic_cache);

  torch::Tensor normalize(const torch::Tensor& obs_seq, const torch::Tensor& lengths) const;  // [N, K, D]
  torch::Tensor log_prob(const torch::Tensor& mean, const torch::Tensor& raw) const;          // [N]
  // Entropy of the Gaussian over u (closed form; independent of the state). With TANH the squashed
  // distribution has no closed-form entropy; the Gaussian one is what is reported and regularised.
  torch::Tensor entropy(const torch::Tensor& mean) const;  // [N]
  torch::Tensor squash(const torch::Tensor& u) const;      // u -> action in the box
  torch::Tensor std() const { return log_std.exp(); }

  void set_obs_stats(const std::vector<double>& mean, const std::vector<double>& var, double count);
  void set_log_std(double value);

  // Weights <-> self-checking blob (see weights_blob.h).
  std::string to_blob();
  void load_blob(const std::string& blob);  // throws std::runtime_error

  Trunk actor{nullptr}, critic{nullptr};  // critic is null when shared_trunk
  torch::nn::Linear actor_head{nullptr}, critic_head{nullptr};
  torch::Tensor log_std;                       // parameter [A]
  torch::Tensor obs_mean, obs_var, obs_count;  // buffers [D], [D], [1] (float32, float32, float64)

 private:
  int obs_dim_, act_dim_, context_;
  bool tanh_;
  double obs_clip_;
  double obs_std_min_;
  torch::Tensor mid_, half_, log_half_sum_;
  std::string architecture_;
};
TORCH_MODULE(ActorCritic);

// Builds [N, K, D] windows + lengths from a single sequence of observations (rows, oldest first):
// the window for row t holds rows max(0, t-K+1)..t. Used by the learner; the runtime keeps its own ring.
void fill_window(const float* rows, int n_rows, int end_row, int K, int D, float* out_window,
                 int64_t* out_len);

}  // namespace fishrl::policy
