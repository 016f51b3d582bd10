# A sweep as a Kubernetes Indexed Job: four pods, each one shard of the same sweep. mimic reads
# JOB_COMPLETION_INDEX (0-based); --shards says how many parts there are (keep it equal to
# `completions`). The parts land on the shared volume; join them with
#   mimic sweep merge /data/sweep-part-*.csv --out /data/sweep.csv
# A pod that is restarted (backoffLimitPerIndex) resumes its own part.
apiVersion: batch/v1
kind: Job
metadata:
  name: mimic-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: mimic:latest          # an image with the mimic binary on its PATH
          command: ["sh", "-c"]
          args:
            - >-
              mimic sweep --n 3,6,13,50 --count 2500 --seed 0 --quiet --resume --shards 4
              --out /data/sweep-part-$(JOB_COMPLETION_INDEX).csv
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: mimic-sweep-data
