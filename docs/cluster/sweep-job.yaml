# A Kubernetes Indexed Job: pod k runs shard k of `completions` (JOB_COMPLETION_INDEX is set by Kubernetes).
# The output directory is a shared volume; run `mecanum-mrac sweep-merge /data/k-lambda` when the Job completes.
apiVersion: batch/v1
kind: Job
metadata:
  name: mrac-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: mecanum-mrac:latest
          env:
            - name: SHARDS
              value: "8"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              mecanum-mrac sweep -s paper-slope
              --vary 'controller.k[*]=lin:20:200:20' --vary 'controller.lambda[*]=log:0.1:2:20'
              --shard "$JOB_COMPLETION_INDEX/$SHARDS" --resume
              --out /data/k-lambda
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: sweeps
