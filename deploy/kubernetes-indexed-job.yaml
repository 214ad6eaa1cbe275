# Runs one tofir dataset or one tofir sweep as N shards on a Kubernetes cluster (docs/deploy.md).
# An Indexed Job gives each pod JOB_COMPLETION_INDEX = 0 .. completions-1; pod i runs
# `--shard i/N` into its own folder on a shared volume, with --resume so that a retried pod keeps
# the frames (or sweep runs) it finished. Then merge once (docs/deploy.md):
#   tofir dataset merge /data/train/shard-* --out /data/train/merged     # WORK=dataset
#   tofir sweep merge /data/sweep/shard-* --out /data/sweep/merged       # WORK=sweep
# Edit: the image, the volume claim, WORK, SHARDS and the dataset's (FRAMES, SPEC) or the sweep's
# (SCENARIO, GRID) settings, and OUT.
#
# SHARDS MUST EQUAL spec.completions. The downward API exposes only the pod's own fields (its
# completion index among them), not the Job's completion count, so the two cannot be tied
# together here: change both. A pod whose index is not below SHARDS (completions > SHARDS) fails
# at once; with completions < SHARDS some shards are never written and the merge refuses the set
# ("frame k ... is in none of the shards given", "run k is in none of the shards given").
apiVersion: batch/v1
kind: Job
metadata:
  name: tofir-shards
spec:
  completionMode: Indexed
  completions: 8        # MUST equal SHARDS below
  parallelism: 8
  backoffLimit: 16      # retries resume where the pod stopped
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: tofir
          image: registry.example.org/tofir:latest
          env:
            - name: WORK      # dataset | sweep
              value: dataset
            - name: SHARDS    # MUST equal spec.completions above
              value: "8"
            - name: OUT       # shard i writes $OUT/shard-i
              value: /data/train
            # WORK=dataset (docs/dataset.md)
            - name: FRAMES
              value: "20000"
            - name: SPEC
              value: /opt/tofir/assets/datasets/mine_people.yaml
            # WORK=sweep (docs/sweep.md): the scenario and the grid options, split at spaces
            # (no globbing, so key paths with [i] need no quotes)
            - name: SCENARIO
              value: /opt/tofir/assets/tests/dust/cpna50_v3.yaml
            - name: GRID
              value: "--set vehicle.speed_mps=1,3,5 --set media[0].visibility_m=5,10,20,40 --repeats 3"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              set -f;
              if [ "$JOB_COMPLETION_INDEX" -ge "$SHARDS" ]; then
              echo "completion index $JOB_COMPLETION_INDEX >= SHARDS=$SHARDS: set SHARDS = completions" >&2;
              exit 2; fi;
              SHARD="$JOB_COMPLETION_INDEX/$SHARDS";
              case "$WORK" in
              dataset) exec tofir dataset "$SPEC" --frames "$FRAMES" --shard "$SHARD" --resume
              --threads 2 --out "$OUT/shard-$JOB_COMPLETION_INDEX";;
              sweep) exec tofir sweep "$SCENARIO" $GRID --shard "$SHARD" --resume --jobs 1
              --threads 2 --out "$OUT/shard-$JOB_COMPLETION_INDEX";;
              *) echo "WORK must be dataset or sweep, got '$WORK'" >&2; exit 2;;
              esac
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 6Gi}
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: tofir-datasets
