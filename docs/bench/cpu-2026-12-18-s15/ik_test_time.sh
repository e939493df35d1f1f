# session 15, this 2-core CPU: the IK gradient test's time before (the finite differences through two
# eager passes, 2fb910f^) and after (one jitted loss, 2fb910f), each tree from git archive, run twice
# alternately. Run from the project root.
set -e
for c in 2fb910f^ 2fb910f; do rm -rf /tmp/iktime-$c && mkdir -p /tmp/iktime-$c && git archive $c | tar -x -C /tmp/iktime-$c; done
for i in 1 2; do
  for c in 2fb910f^ 2fb910f; do
    (cd /tmp/iktime-$c && python -m pytest -q tests/test_ik.py -k grad_is_finite --durations=1 -p no:cacheprovider 2>&1 \
      | grep "s call" | sed "s/^/$c /")
  done
done
