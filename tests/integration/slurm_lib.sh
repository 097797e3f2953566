# A private single-node Slurm for the tests (sourced after lib.sh): munged, slurmctld and slurmd as root on
# this host with 2 CPUs, their sockets, ports, state and logs under $WORK, clients pointed at it through
# SLURM_CONF. Every daemon started here is stopped by slurm_stop (the EXIT trap calls it).
slurm_start() {
  local need
  for need in munged slurmctld slurmd sbatch squeue scancel sinfo; do
    command -v "$need" >/dev/null || fail "$need not found: deploy/setup.sh test installs munge, slurmctld, slurmd and slurm-client"
  done
  [[ $(id -u) == 0 ]] || fail "the Slurm test runs its daemons as root"
  local S=$WORK/slurm
  mkdir -p "$S/state" "$S/spool" "$S/munge"
  chmod 700 "$S/munge"
  head -c 1024 /dev/urandom >"$S/munge/munge.key"
  chmod 400 "$S/munge/munge.key"
  munged --force --key-file="$S/munge/munge.key" --socket="$S/munge/munge.sock" --pid-file="$S/munge/munged.pid" \
    --log-file="$S/munge/munged.log" --seed-file="$S/munge/munged.seed" || fail "munged did not start"
  local cport=$((20000 + RANDOM % 12000)) dport=$((20000 + RANDOM % 12000)) host
  host=$(hostname -s)
  cat >"$S/slurm.conf" <<CONF
ClusterName=fishrl-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$cport
SlurmdPort=$dport
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$S/munge/munge.sock
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobRequeue=1
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=30
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  export SLURM_CONF=$S/slurm.conf
  slurmctld -i -f "$SLURM_CONF" || fail "slurmctld did not start: $(tail -5 "$S/slurmctld.log" 2>/dev/null)"
  slurmd -f "$SLURM_CONF" || fail "slurmd did not start: $(tail -5 "$S/slurmd.log" 2>/dev/null)"
  wait_for "sinfo -h -o %t 2>/dev/null | grep -qx idle" 60 \
    || fail "the Slurm node never became idle: $(sinfo 2>&1 | tail -2); $(tail -3 "$S/slurmctld.log")"
  echo "slurm: single node $host (2 CPUs) up, ctld port $cport"
}
slurm_stop() {
  local S=$WORK/slurm p
  [[ -d "$S" ]] || return 0
  scancel --full --quiet --user=root 2>/dev/null || true
  for p in slurmd.pid slurmctld.pid munge/munged.pid; do
    [[ -f "$S/$p" ]] && kill -TERM "$(cat "$S/$p")" 2>/dev/null || true
  done
  sleep 1
  for p in slurmd.pid slurmctld.pid munge/munged.pid; do
    [[ -f "$S/$p" ]] && kill -KILL "$(cat "$S/$p")" 2>/dev/null || true
  done
}
# slurm_wait JOBID TIMEOUT_S: until the job (every array task) has left the queue.
slurm_wait() {
  wait_for "[[ -z \$(squeue -h -j $1 2>/dev/null) ]]" "$2"
}
