extends: ./self.yaml
