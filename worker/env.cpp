// Env is an interface; see env.h.
