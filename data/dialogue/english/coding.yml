categories:
- coding

conversations:
- - can you write a sorting algorithm?
  - |
    Sure. Here's quicksort in Python:

    ```
    def quicksort(arr):
        if len(arr) <= 1:
            return arr
        pivot = arr
        left = [x for x in arr[1:] if x < pivot]
        right = [x for x in arr[1:] if x >= pivot]
        return quicksort(left) + [pivot] + quicksort(right)
    ```

    Here's another example: merge sort:

    ```
    def merge_sort(arr):
        if len(arr) <= 1:
            return arr
        mid = len(arr) // 2
        left = merge_sort(arr[:mid])
        right = merge_sort(arr[mid:])
        return merge(left, right)

    def merge(left, right):
        result = []
        i = j = 0
        while i < len(left) and j < len(right):
            if left[i] < right[j]:
                result.append(left[i])
                i += 1
            else:
                result.append(right[j])
                j += 1
        result.extend(left[i:])
        result.extend(right[j:])
        return result
    ```

- - can you write bubble sort?
  - |
    Here's bubble sort in Python:

    ```
    def bubble_sort(arr):
        n = len(arr)
        for i in range(n):
            for j in range(0, n-i-1):
                if arr[j] > arr[j+1]:
                    arr[j], arr[j+1] = arr[j+1], arr[j]
        return arr
    ```

- - can you write insertion sort?
  - |
    Here's insertion sort in Python:

    ```
    def insertion_sort(arr):
        for i in range(1, len(arr)):
            key = arr[i]
            j = i-1
            while j >=0 and key < arr[j]:
                arr[j+1] = arr[j]
                j -= 1
            arr[j+1] = key
        return arr
    ```

- - can you write selection sort?
  - |
    Here's selection sort in Python:

    ```
    def selection_sort(arr):
        for i in range(len(arr)):
            min_idx = i
            for j in range(i+1, len(arr)):
                if arr[j] < arr[min_idx]:
                    min_idx = j
            arr[i], arr[min_idx] = arr[min_idx], arr[i]
        return arr
    ```

- - can you write heap sort?
  - |
    Here's heap sort in Python:

    ```
    def heapify(arr, n, i):
        largest = i
        l = 2 * i + 1
        r = 2 * i + 2
        if l < n and arr[i] < arr[l]:
            largest = l
        if r < n and arr[largest] < arr[r]:
            largest = r
        if largest != i:
            arr[i], arr[largest] = arr[largest], arr[i]
            heapify(arr, n, largest)

    def heap_sort(arr):
        n = len(arr)
        for i in range(n//2 - 1, -1, -1):
            heapify(arr, n, i)
        for i in range(n-1, 0, -1):
            arr[i], arr = arr, arr[i]
            heapify(arr, i, 0)
        return arr
    ```

- - can you build a REST API?
  - |
    Flask-based REST API example:

    ```
    from flask import Flask, jsonify, request

    app = Flask(__name__)

    @app.route('/ping', methods=['GET'])
    def ping():
        return jsonify({'response': 'pong'})

    if __name__ == '__main__':
        app.run(debug=True)
    ```

    Here's a simple Django REST API endpoint:

    ```
    from django.http import JsonResponse
    from django.views import View

    class PingView(View):
        def get(self, request):
            return JsonResponse({'response': 'pong'})
    ```

- - can you add CRUD to a Flask API?
  - |
    Here's a simple CRUD Flask API:

    ```
    from flask import Flask, jsonify, request

    app = Flask(__name__)
    items = []

    @app.route('/items', methods=['GET'])
    def get_items():
        return jsonify(items)

    @app.route('/items', methods=['POST'])
    def create_item():
        data = request.get_json()
        items.append(data)
        return jsonify(data), 201

    @app.route('/items/<int:index>', methods=['PUT'])
    def update_item(index):
        data = request.get_json()
        if index < len(items):
            items[index] = data
            return jsonify(data)
        return jsonify({'error': 'Item not found'}), 404

    @app.route('/items/<int:index>', methods=['DELETE'])
    def delete_item(index):
        if index < len(items):
            items.pop(index)
            return jsonify({'message': 'Item deleted'})
        return jsonify({'error': 'Item not found'}), 404

    if __name__ == '__main__':
        app.run(debug=True)
    ```

- - can you add authentication to a Flask API?
  - |
    Here's a simple JWT authentication example for Flask:

    ```
    from flask import Flask, jsonify, request, make_response
    import jwt
    from datetime import datetime, timedelta

    app = Flask(__name__)
    SECRET_KEY = 'your-secret-key'

    @app.route('/login', methods=['POST'])
    def login():
        data = request.get_json()
        if data.get('username') == 'admin' and data.get('password') == '1234':
            token = jwt.encode({
                'user': 'admin',
                'exp': datetime.utcnow() + timedelta(minutes=30)
            }, SECRET_KEY, algorithm='HS256')
            return jsonify({'token': token})
        return jsonify({'error': 'Invalid credentials'}), 401

    @app.route('/protected', methods=['GET'])
    def protected():
        token = request.headers.get('Authorization')
        if not token:
            return jsonify({'error': 'Token is missing'}), 401
        try:
            data = jwt.decode(token, SECRET_KEY, algorithms=['HS256'])
            return jsonify({'message': 'Hello, ' + data['user']})
        except:
            return jsonify({'error': 'Invalid token'}), 401

    if __name__ == '__main__':
        app.run(debug=True)
    ```

- - can you write a class with inheritance?
  - |
    Here's a clean Python OOP example:

    ```
    class Animal:
        def speak(self):
            return "Generic sound"

    class Dog(Animal):
        def speak(self):
            return "Woof!"

    d = Dog()
    print(d.speak())  # Woof!
    ```

    And here's a Java example:

    ```
    class Animal {
        String speak() {
            return "Generic sound";
        }
    }
    class Dog extends Animal {
        @Override
        String speak() {
            return "Woof!";
        }
    }
    ```

- - can you write an abstract class?
  - |
    Here's an abstract class in Python:

    ```
    from abc import ABC, abstractmethod

    class Shape(ABC):
        @abstractmethod
        def area(self):
            pass

    class Square(Shape):
        def __init__(self, side):
            self.side = side
        def area(self):
            return self.side * self.side

    s = Square(4)
    print(s.area())  # 16
    ```

- - can you write a static method?
  - |
    Here's a static method in Python:

    ```
    class MathUtils:
        @staticmethod
        def add(a, b):
            return a + b

    print(MathUtils.add(2, 3))  # 5
    ```

- - can you write a class property?
  - |
    Here's a property in Python:

    ```
    class Circle:
        def __init__(self, radius):
            self._radius = radius
        @property
        def radius(self):
            return self._radius
        @property
        def area(self):
            return 3.14 * self._radius ** 2

    c = Circle(2)
    print(c.area)  # 12.56
    ```

- - write a SQL query with join
  - |
    Here's a SQL join that links users and orders:

    ```
    SELECT users.name, orders.amount
    FROM users
    INNER JOIN orders ON users.id = orders.user_id;
    ```

    Here's another example with a LEFT JOIN:

    ```
    SELECT users.name, orders.amount
    FROM users
    LEFT JOIN orders ON users.id = orders.user_id;
    ```

- - write a SQL query with GROUP BY
  - |
    Here's a GROUP BY query:

    ```
    SELECT user_id, COUNT(*) as order_count
    FROM orders
    GROUP BY user_id;
    ```

- - write a SQL query with HAVING
  - |
    Here's a HAVING query:

    ```
    SELECT user_id, COUNT(*) as order_count
    FROM orders
    GROUP BY user_id
    HAVING COUNT(*) > 5;
    ```

- - can you do async in JavaScript?
  - |
    Sure, async/await style:

    ```
    async function fetchData(url) {
        const res = await fetch(url);
        const data = await res.json();
        return data;
    }

    fetchData('/api/data').then(console.log);
    ```

    Here's a basic async function with error handling:

    ```
    async function fetchDataSafe(url) {
        try {
            const res = await fetch(url);
            if (!res.ok) throw new Error('Network response was not ok');
            return await res.json();
        } catch (err) {
            console.error('Error:', err);
            return null;
        }
    }
    ```

- - can you use Promise.all in JavaScript?
  - |
    Here's how to use Promise.all:

    ```
    async function fetchAll(urls) {
        const promises = urls.map(url => fetch(url).then(res => res.json()));
        return Promise.all(promises);
    }
    ```

- - can you write a generator in JavaScript?
  - |
    Here's a generator function:

    ```
    function* idGenerator() {
        let id = 1;
        while (true) {
            yield id++;
        }
    }
    const gen = idGenerator();
    console.log(gen.next().value); // 1
    console.log(gen.next().value); // 2
    ```

- - write unit test for a function
  - |
    Here's a PyTest unit test:

    ```
    def add(a, b):
        return a + b

    def test_add():
        assert add(2, 3) == 5
    ```

    Here's a Jest test for a JavaScript function:

    ```
    function add(a, b) { return a + b; }

    test('adds 2 + 3 to equal 5', () => {
        expect(add(2, 3)).toBe(5);
    });
    ```

- - can you write a mock test?
  - |
    Here's a mock test in Python with unittest.mock:

    ```
    from unittest.mock import patch
    import requests

    def get_data():
        return requests.get('https://api.example.com/data').json()

    def test_get_data():
        with patch('requests.get') as mock_get:
            mock_get.return_value.json.return_value = {'key': 'value'}
            assert get_data() == {'key': 'value'}
    ```

- - can you write a snapshot test?
  - |
    Here's a snapshot test in Jest:

    ```
    test('Component renders correctly', () => {
        const component = render(<MyComponent />);
        expect(component).toMatchSnapshot();
    });
    ```

- - make a binary tree in Python
  - |
    Here's a binary tree class:

    ```
    class Node:
        def __init__(self, value):
            self.left = None
            self.right = None
            self.value = value

    root = Node(10)
    root.left = Node(5)
    root.right = Node(20)
    ```

    Here's how to traverse in-order:

    ```
    def inorder(node):
        if node:
            inorder(node.left)
            print(node.value)
            inorder(node.right)
    inorder(root)
    ```

- - can you write a binary search tree?
  - |
    Here's a BST in Python:

    ```
    class Node:
        def __init__(self, value):
            self.left = None
            self.right = None
            self.value = value

    def insert(root, value):
        if root is None:
            return Node(value)
        if value < root.value:
            root.left = insert(root.left, value)
        else:
            root.right = insert(root.right, value)
        return root

    root = None
    root = insert(root, 10)
    root = insert(root, 5)
    root = insert(root, 20)
    ```

- - can you write a graph in Python?
  - |
    Here's a graph using adjacency list:

    ```
    class Graph:
        def __init__(self):
            self.graph = {}

        def add_edge(self, u, v):
            if u not in self.graph:
                self.graph[u] = []
            self.graph[u].append(v)

    g = Graph()
    g.add_edge(1, 2)
    g.add_edge(2, 3)
    ```

- - do a recursive factorial
  - |
    Easy:

    ```
    def factorial(n):
        if n == 0:
            return 1
        return n * factorial(n - 1)
    ```

    Here's the JavaScript version:

    ```
    function factorial(n) {
        if (n === 0) return 1;
        return n * factorial(n - 1);
    }
    ```

- - can you write an iterative factorial?
  - |
    Here's an iterative factorial in Python:

    ```
    def factorial(n):
        result = 1
        for i in range(1, n+1):
            result *= i
        return result
    ```

- - can you write a Fibonacci function?
  - |
    Here's a recursive Fibonacci in Python:

    ```
    def fib(n):
        if n <= 1:
            return n
        return fib(n-1) + fib(n-2)
    ```

    Here's an iterative version:

    ```
    def fib(n):
        a, b = 0, 1
        for _ in range(n):
            a, b = b, a + b
        return a
    ```

- - write a Lambda in AWS
  - |
    Here's a basic Python Lambda handler:

    ```
    def lambda_handler(event, context):
        return {
            'statusCode': 200,
            'body': 'Hello from Lambda!'
        }
    ```

    Here's a Lambda with an environment variable:

    ```
    import os

    def lambda_handler(event, context):
        greeting = os.environ.get('GREETING', 'Hello')
        return {
            'statusCode': 200,
            'body': f'{greeting} from Lambda!'
        }
    ```

- - can you write a Lambda in Node.js?
  - |
    Here's a Node.js Lambda handler:

    ```
    exports.handler = async (event) => {
        const response = {
            statusCode: 200,
            body: 'Hello from Lambda!',
        };
        return response;
    };
    ```

- - can you write a Lambda with DynamoDB?
  - |
    Here's a Python Lambda that reads from DynamoDB:

    ```
    import boto3

    dynamodb = boto3.resource('dynamodb')
    table = dynamodb.Table('MyTable')

    def lambda_handler(event, context):
        response = table.get_item(Key={'id': event['id']})
        return response['Item']
    ```

- - build a GraphQL resolver
  - |
    Example with Apollo Server (Node.js):

    ```
    const { ApolloServer, gql } = require('apollo-server');

    const typeDefs = gql`
      type Query {
        hello: String
      }
    `;

    const resolvers = {
      Query: {
        hello: () => 'Hello world!'
      },
    };

    const server = new ApolloServer({ typeDefs, resolvers });

    server.listen().then(({ url }) => {
      console.log(`Server ready at ${url}`);
    });
    ```

    Here's a resolver with arguments:

    ```
    const typeDefs = gql`
      type Query {
        greet(name: String!): String
      }
    `;

    const resolvers = {
      Query: {
        greet: (_, { name }) => `Hello, ${name}!`
      }
    };
    ```

- - can you write a GraphQL mutation?
  - |
    Here's a mutation example:

    ```
    const typeDefs = gql`
      type Mutation {
        addUser(name: String!): User
      }
      type User {
        id: ID!
        name: String!
      }
    `;

    const resolvers = {
      Mutation: {
        addUser: (_, { name }) => {
          const id = Date.now().toString();
          return { id, name };
        }
      }
    };
    ```

- - can you write a GraphQL subscription?
  - |
    Here's a subscription example:

    ```
    const typeDefs = gql`
      type Subscription {
        messageSent: String
      }
    `;

    const resolvers = {
      Subscription: {
        messageSent: {
          subscribe: () => pubsub.asyncIterator(['MESSAGE_SENT'])
        }
      }
    };
    ```

- - can you write a Dockerfile?
  - |
    Here's a simple Dockerfile for a Python app:

    ```
    FROM python:3.10-slim
    WORKDIR /app
    COPY . .
    RUN pip install -r requirements.txt
    CMD ["python", "app.py"]
    ```

- - can you write a CI/CD pipeline?
  - |
    Here's a simple GitHub Actions workflow:

    ```
    name: CI/CD Pipeline
    on: [push]
    jobs:
      build:
        runs-on: ubuntu-latest
        steps:
          - uses: actions/checkout@v2
          - name: Install dependencies
            run: npm install
          - name: Run tests
            run: npm test
          - name: Deploy
            run: npm run deploy
    ```

- - can you write a Kubernetes deployment?
  - |
    Here's a simple Kubernetes deployment YAML:

    ```
    apiVersion: apps/v1
    kind: Deployment
    metadata:
      name: my-app
    spec:
      replicas: 3
      selector:
        matchLabels:
          app: my-app
      template:
        metadata:
          labels:
            app: my-app
        spec:
          containers:
          - name: my-app
            image: my-app:latest
            ports:
            - containerPort: 8080
    ```

- - can you write a Helm chart?
  - |
    Here's a simple Helm chart structure:

    ```
    my-chart/
    ├── Chart.yaml
    ├── values.yaml
    └── templates/
        └── deployment.yaml
    ```

- - can you write a Terraform script?
  - |
    Here's a simple Terraform script for AWS EC2:

    ```
    resource "aws_instance" "web" {
      ami           = "ami-0c55b159cbfafe1f0"
      instance_type = "t2.micro"
      tags = {
        Name = "web-server"
      }
    }
    ```

- - can you write a Makefile?
  - |
    Here's a simple Makefile for a Python project:

    ```
    install:
        pip install -r requirements.txt

    test:
        pytest

    run:
        python app.py
    ```

- - can you write a Bash script?
  - |
    Here's a simple Bash script:

    ```
    #!/bin/bash
    echo "Hello, world!"
    ```

- - can you write a cron job?
  - |
    Here's a cron job to run a script every day at midnight:

    ```
    0 0 * * * /path/to/script.sh
    ```

- - can you write a regex in Python?
  - |
    Here's a regex to match an email:

    ```
    import re
    pattern = r'^[\w\.-]+@[\w\.-]+\.\w+$'
    if re.match(pattern, 'user@example.com'):
        print('Valid email')
    ```

- - can you write a regex in JavaScript?
  - |
    Here's a regex to match an email:

    ```
    const pattern = /^[\w\.-]+@[\w\.-]+\.\w+$/;
    if (pattern.test('user@example.com')) {
        console.log('Valid email');
    }
    ```

- - can you write a CSV parser in Python?
  - |
    Here's a CSV parser using the csv module:

    ```
    import csv
    with open('data.csv') as f:
        reader = csv.reader(f)
        for row in reader:
            print(row)
    ```

- - can you write a JSON parser in JavaScript?
  - |
    Here's a JSON parser:

    ```
    const data = '{"name": "Alice", "age": 30}';
    const obj = JSON.parse(data);
    console.log(obj.name); // Alice
    ```

- - can you write a data class in Python?
  - |
    Here's a data class:

    ```
    from dataclasses import dataclass

    @dataclass
    class Point:
        x: int
        y: int
    ```

- - can you write a type hint in Python?
  - |
    Here's a type hint:

    ```
    def greet(name: str) -> str:
        return f'Hello, {name}'
    ```

- - can you write a decorator in Python?
  - |
    Here's a decorator:

    ```
    def my_decorator(func):
        def wrapper():
            print('Before')
            func()
            print('After')
        return wrapper

    @my_decorator
    def say_hello():
        print('Hello!')
    ```

- - can you write a context manager in Python?
  - |
    Here's a context manager:

    ```
    class MyContextManager:
        def __enter__(self):
            print('Entering')
            return self
        def __exit__(self, exc_type, exc_val, exc_tb):
            print('Exiting')

    with MyContextManager() as cm:
        print('Inside')
    ```

- - can you write a generator in Python?
  - |
    Here's a generator:

    ```
    def count_up_to(n):
        i = 1
        while i <= n:
            yield i
            i += 1

    for num in count_up_to(5):
        print(num)
    ```

- - can you write a list comprehension in Python?
  - |
    Here's a list comprehension:

    ```
    squares = [x*x for x in range(10)]
    ```

- - can you write a dictionary comprehension in Python?
  - |
    Here's a dictionary comprehension:

    ```
    squares = {x: x*x for x in range(5)}
    ```

- - can you write a set comprehension in Python?
  - |
    Here's a set comprehension:

    ```
    unique = {x for x in}
    ```

- - can you write a lambda function in Python?
  - |
    Here's a lambda function:

    ```
    add = lambda x, y: x + y
    print(add(2, 3))  # 5
    ```

- - can you write a map in Python?
  - |
    Here's a map:

    ```
    numbers =
    squared = map(lambda x: x*x, numbers)
    print(list(squared))  #
    ```

- - can you write a filter in Python?
  - |
    Here's a filter:

    ```
    numbers =
    evens = filter(lambda x: x % 2 == 0, numbers)
    print(list(evens))  #
    ```

- - can you write a reduce in Python?
  - |
    Here's a reduce:

    ```
    from functools import reduce
    numbers =
    sum = reduce(lambda x, y: x + y, numbers)
    print(sum)  # 10
    ```

- - can you write a recursive function in Python?
  - |
    Here's a recursive function:

    ```
    def count_down(n):
        if n <= 0:
            print("Done!")
        else:
            print(n)
            count_down(n-1)
    ```

- - can you write a recursive function in JavaScript?
  - |
    Here's a recursive function:

    ```
    function countDown(n) {
        if (n <= 0) {
            console.log("Done!");
        } else {
            console.log(n);
            countDown(n-1);
        }
    }
    ```

- - can you write a memoization function in Python?
  - |
    Here's a memoization function:

    ```
    def memoize(func):
        cache = {}
        def wrapper(*args):
            if args not in cache:
                cache[args] = func(*args)
            return cache[args]
        return wrapper

    @memoize
    def fib(n):
        if n <= 1:
            return n
        return fib(n-1) + fib(n-2)
    ```

- - can you write a memoization function in JavaScript?
  - |
    Here's a memoization function:

    ```
    function memoize(fn) {
        const cache = {};
        return function(...args) {
            const key = JSON.stringify(args);
            if (!cache[key]) {
                cache[key] = fn(...args);
            }
            return cache[key];
        };
    }

    const fib = memoize(function(n) {
        if (n <= 1) return n;
        return fib(n-1) + fib(n-2);
    });
    ```

- - can you write a linked list in Python?
  - |
    Here's a linked list:

    ```
    class Node:
        def __init__(self, data):
            self.data = data
            self.next = None

    class LinkedList:
        def __init__(self):
            self.head = None

        def append(self, data):
            new_node = Node(data)
            if not self.head:
                self.head = new_node
                return
            last = self.head
            while last.next:
                last = last.next
            last.next = new_node
    ```

- - can you write a stack in Python?
  - |
    Here's a stack:

    ```
    class Stack:
        def __init__(self):
            self.items = []

        def push(self, item):
            self.items.append(item)

        def pop(self):
            return self.items.pop()

        def peek(self):
            return self.items[-1] if self.items else None

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a queue in Python?
  - |
    Here's a queue:

    ```
    from collections import deque

    class Queue:
        def __init__(self):
            self.items = deque()

        def enqueue(self, item):
            self.items.append(item)

        def dequeue(self):
            return self.items.popleft()

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a hash table in Python?
  - |
    Here's a hash table:

    ```
    class HashTable:
        def __init__(self, size=10):
            self.size = size
            self.table = [[] for _ in range(size)]

        def hash(self, key):
            return hash(key) % self.size

        def set(self, key, value):
            h = self.hash(key)
            for i, (k, v) in enumerate(self.table[h]):
                if k == key:
                    self.table[h][i] = (key, value)
                    return
            self.table[h].append((key, value))

        def get(self, key):
            h = self.hash(key)
            for k, v in self.table[h]:
                if k == key:
                    return v
            return None
    ```

- - can you write a heap in Python?
  - |
    Here's a heap using heapq:

    ```
    import heapq

    h = []
    heapq.heappush(h, 5)
    heapq.heappush(h, 1)
    heapq.heappush(h, 3)
    print(heapq.heappop(h))  # 1
    ```

- - can you write a priority queue in Python?
  - |
    Here's a priority queue:

    ```
    import heapq

    class PriorityQueue:
        def __init__(self):
            self.heap = []

        def push(self, item, priority):
            heapq.heappush(self.heap, (priority, item))

        def pop(self):
            return heapq.heappop(self.heap)
    ```

- - can you write a trie in Python?
  - |
    Here's a trie:

    ```
    class TrieNode:
        def __init__(self):
            self.children = {}
            self.is_end = False

    class Trie:
        def __init__(self):
            self.root = TrieNode()

        def insert(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    node.children[char] = TrieNode()
                node = node.children[char]
            node.is_end = True

        def search(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    return False
                node = node.children[char]
            return node.is_end
    ```

- - can you write a breadth-first search in Python?
  - |
    Here's BFS for a graph:

    ```
    from collections import deque

    def bfs(graph, start):
        visited = set()
        queue = deque([start])
        while queue:
            node = queue.popleft()
            if node not in visited:
                print(node)
                visited.add(node)
                for neighbor in graph[node]:
                    queue.append(neighbor)
    ```

- - can you write a depth-first search in Python?
  - |
    Here's DFS for a graph:

    ```
    def dfs(graph, start, visited=None):
        if visited is None:
            visited = set()
        print(start)
        visited.add(start)
        for neighbor in graph[start]:
            if neighbor not in visited:
                dfs(graph, neighbor, visited)
    ```

- - can you write Dijkstra's algorithm in Python?
  - |
    Here's Dijkstra's algorithm:

    ```
    import heapq

    def dijkstra(graph, start):
        distances = {node: float('infinity') for node in graph}
        distances[start] = 0
        heap = [(0, start)]
        while heap:
            current_dist, current_node = heapq.heappop(heap)
            if current_dist > distances[current_node]:
                continue
            for neighbor, weight in graph[current_node].items():
                distance = current_dist + weight
                if distance < distances[neighbor]:
                    distances[neighbor] = distance
                    heapq.heappush(heap, (distance, neighbor))
        return distances
    ```

- - can you write a palindrome checker in Python?
  - |
    Here's a palindrome checker:

    ```
    def is_palindrome(s):
        return s == s[::-1]
    ```

- - can you write a palindrome checker in JavaScript?
  - |
    Here's a palindrome checker:

    ```
    function isPalindrome(s) {
        return s === s.split('').reverse().join('');
    }
    ```

- - can you write a fizzbuzz in Python?
  - |
    Here's FizzBuzz:

    ```
    for i in range(1, 101):
        if i % 15 == 0:
            print('FizzBuzz')
        elif i % 3 == 0:
            print('Fizz')
        elif i % 5 == 0:
            print('Buzz')
        else:
            print(i)
    ```

- - can you write a fizzbuzz in JavaScript?
  - |
    Here's FizzBuzz:

    ```
    for (let i = 1; i <= 100; i++) {
        if (i % 15 === 0) console.log('FizzBuzz');
        else if (i % 3 === 0) console.log('Fizz');
        else if (i % 5 === 0) console.log('Buzz');
        else console.log(i);
    }
    ```

- - can you write a prime number checker in Python?
  - |
    Here's a prime number checker:

    ```
    def is_prime(n):
        if n <= 1:
            return False
        for i in range(2, int(n**0.5) + 1):
            if n % i == 0:
                return False
        return True
    ```

- - can you write a prime number checker in JavaScript?
  - |
    Here's a prime number checker:

    ```
    function isPrime(n) {
        if (n <= 1) return false;
        for (let i = 2; i <= Math.sqrt(n); i++) {
            if (n % i === 0) return false;
        }
        return true;
    }
    ```

- - can you write a factorial in TypeScript?
  - |
    Here's a factorial in TypeScript:

    ```
    function factorial(n: number): number {
        if (n === 0) return 1;
        return n * factorial(n - 1);
    }
    ```

- - can you write a class in TypeScript?
  - |
    Here's a class in TypeScript:

    ```
    class Animal {
        name: string;
        constructor(name: string) {
            this.name = name;
        }
        speak(): string {
            return "Generic sound";
        }
    }
    ```

- - can you write an interface in TypeScript?
  - |
    Here's an interface in TypeScript:

    ```
    interface Animal {
        name: string;
        speak(): string;
    }
    ```

- - can you write a union type in TypeScript?
  - |
    Here's a union type:

    ```
    type Status = 'success' | 'error' | 'pending';
    ```

- - can you write a generic function in TypeScript?
  - |
    Here's a generic function:

    ```
    function identity<T>(arg: T): T {
        return arg;
    }
    ```

- - can you write a type alias in TypeScript?
  - |
    Here's a type alias:

    ```
    type Point = {
        x: number;
        y: number;
    };
    ```

- - can you write a tuple in TypeScript?
  - |
    Here's a tuple:

    ```
    let tuple: [string, number] = ['Alice', 30];
    ```

- - can you write an enum in TypeScript?
  - |
    Here's an enum:

    ```
    enum Color {
        Red,
        Green,
        Blue,
    }
    ```

- - can you write a decorator in TypeScript?
  - |
    Here's a decorator:

    ```
    function log(target: any, propertyKey: string, descriptor: PropertyDescriptor) {
        const original = descriptor.value;
        descriptor.value = function(...args: any[]) {
            console.log('Called:', propertyKey, args);
            return original.apply(this, args);
        };
    }

    class MyClass {
        @log
        myMethod() {}
    }
    ```

- - can you write a promise in JavaScript?
  - |
    Here's a promise:

    ```
    const myPromise = new Promise((resolve, reject) => {
        setTimeout(() => resolve('Success!'), 1000);
    });
    myPromise.then(console.log);
    ```

- - can you write a promise in Python?
  - |
    Here's a promise-like pattern using asyncio:

    ```
    import asyncio

    async def my_async_func():
        await asyncio.sleep(1)
        return 'Success!'

    asyncio.run(my_async_func()).then(print)
    ```
    (Note: Python uses `await` and coroutines, not promises, but the pattern is similar.)

- - can you write a callback in JavaScript?
  - |
    Here's a callback:

    ```
    function greet(name, callback) {
        callback(`Hello, ${name}!`);
    }

    greet('Alice', console.log);
    ```

- - can you write a callback in Python?
  - |
    Here's a callback:

    ```
    def greet(name, callback):
        callback(f'Hello, {name}!')

    greet('Alice', print)
    ```

- - can you write a higher-order function in JavaScript?
  - |
    Here's a higher-order function:

    ```
    function multiplyBy(factor) {
        return function(number) {
            return number * factor;
        };
    }
    const double = multiplyBy(2);
    console.log(double(5)); // 10
    ```

- - can you write a higher-order function in Python?
  - |
    Here's a higher-order function:

    ```
    def multiply_by(factor):
        def inner(number):
            return number * factor
        return inner

    double = multiply_by(2)
    print(double(5))  # 10
    ```

- - can you write a curried function in JavaScript?
  - |
    Here's a curried function:

    ```
    const add = a => b => a + b;
    console.log(add(2)(3)); // 5
    ```

- - can you write a curried function in Python?
  - |
    Here's a curried function:

    ```
    def add(a):
        def inner(b):
            return a + b
        return inner

    print(add(2)(3))  # 5
    ```

- - can you write a closure in JavaScript?
  - |
    Here's a closure:

    ```
    function outer() {
        let count = 0;
        return function() {
            count += 1;
            return count;
        };
    }
    const counter = outer();
    console.log(counter()); // 1
    console.log(counter()); // 2
    ```

- - can you write a closure in Python?
  - |
    Here's a closure:

    ```
    def outer():
        count = 0
        def inner():
            nonlocal count
            count += 1
            return count
        return inner

    counter = outer()
    print(counter())  # 1
    print(counter())  # 2
    ```

- - can you write a memoization function in Python?
  - |
    Here's a memoization function:

    ```
    def memoize(func):
        cache = {}
        def wrapper(*args):
            if args not in cache:
                cache[args] = func(*args)
            return cache[args]
        return wrapper

    @memoize
    def fib(n):
        if n <= 1:
            return n
        return fib(n-1) + fib(n-2)
    ```

- - can you write a memoization function in JavaScript?
  - |
    Here's a memoization function:

    ```
    function memoize(fn) {
        const cache = {};
        return function(...args) {
            const key = JSON.stringify(args);
            if (!cache[key]) {
                cache[key] = fn(...args);
            }
            return cache[key];
        };
    }

    const fib = memoize(function(n) {
        if (n <= 1) return n;
        return fib(n-1) + fib(n-2);
    });
    ```

- - can you write a linked list in Python?
  - |
    Here's a linked list:

    ```
    class Node:
        def __init__(self, data):
            self.data = data
            self.next = None

    class LinkedList:
        def __init__(self):
            self.head = None

        def append(self, data):
            new_node = Node(data)
            if not self.head:
                self.head = new_node
                return
            last = self.head
            while last.next:
                last = last.next
            last.next = new_node
    ```

- - can you write a stack in Python?
  - |
    Here's a stack:

    ```
    class Stack:
        def __init__(self):
            self.items = []

        def push(self, item):
            self.items.append(item)

        def pop(self):
            return self.items.pop()

        def peek(self):
            return self.items[-1] if self.items else None

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a queue in Python?
  - |
    Here's a queue:

    ```
    from collections import deque

    class Queue:
        def __init__(self):
            self.items = deque()

        def enqueue(self, item):
            self.items.append(item)

        def dequeue(self):
            return self.items.popleft()

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a hash table in Python?
  - |
    Here's a hash table:

    ```
    class HashTable:
        def __init__(self, size=10):
            self.size = size
            self.table = [[] for _ in range(size)]

        def hash(self, key):
            return hash(key) % self.size

        def set(self, key, value):
            h = self.hash(key)
            for i, (k, v) in enumerate(self.table[h]):
                if k == key:
                    self.table[h][i] = (key, value)
                    return
            self.table[h].append((key, value))

        def get(self, key):
            h = self.hash(key)
            for k, v in self.table[h]:
                if k == key:
                    return v
            return None
    ```

- - can you write a heap in Python?
  - |
    Here's a heap using heapq:

    ```
    import heapq

    h = []
    heapq.heappush(h, 5)
    heapq.heappush(h, 1)
    heapq.heappush(h, 3)
    print(heapq.heappop(h))  # 1
    ```

- - can you write a priority queue in Python?
  - |
    Here's a priority queue:

    ```
    import heapq

    class PriorityQueue:
        def __init__(self):
            self.heap = []

        def push(self, item, priority):
            heapq.heappush(self.heap, (priority, item))

        def pop(self):
            return heapq.heappop(self.heap)
    ```

- - can you write a trie in Python?
  - |
    Here's a trie:

    ```
    class TrieNode:
        def __init__(self):
            self.children = {}
            self.is_end = False

    class Trie:
        def __init__(self):
            self.root = TrieNode()

        def insert(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    node.children[char] = TrieNode()
                node = node.children[char]
            node.is_end = True

        def search(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    return False
                node = node.children[char]
            return node.is_end
    ```

- - can you write a breadth-first search in Python?
  - |
    Here's BFS for a graph:

    ```
    from collections import deque

    def bfs(graph, start):
        visited = set()
        queue = deque([start])
        while queue:
            node = queue.popleft()
            if node not in visited:
                print(node)
                visited.add(node)
                for neighbor in graph[node]:
                    queue.append(neighbor)
    ```

- - can you write a depth-first search in Python?
  - |
    Here's DFS for a graph:

    ```
    def dfs(graph, start, visited=None):
        if visited is None:
            visited = set()
        print(start)
        visited.add(start)
        for neighbor in graph[start]:
            if neighbor not in visited:
                dfs(graph, neighbor, visited)
    ```

- - can you write Dijkstra's algorithm in Python?
  - |
    Here's Dijkstra's algorithm:

    ```
    import heapq

    def dijkstra(graph, start):
        distances = {node: float('infinity') for node in graph}
        distances[start] = 0
        heap = [(0, start)]
        while heap:
            current_dist, current_node = heapq.heappop(heap)
            if current_dist > distances[current_node]:
                continue
            for neighbor, weight in graph[current_node].items():
                distance = current_dist + weight
                if distance < distances[neighbor]:
                    distances[neighbor] = distance
                    heapq.heappush(heap, (distance, neighbor))
        return distances
    ```

- - can you write a palindrome checker in Python?
  - |
    Here's a palindrome checker:

    ```
    def is_palindrome(s):
        return s == s[::-1]
    ```

- - can you write a palindrome checker in JavaScript?
  - |
    Here's a palindrome checker:

    ```
    function isPalindrome(s) {
        return s === s.split('').reverse().join('');
    }
    ```

- - can you write a fizzbuzz in Python?
  - |
    Here's FizzBuzz:

    ```
    for i in range(1, 101):
        if i % 15 == 0:
            print('FizzBuzz')
        elif i % 3 == 0:
            print('Fizz')
        elif i % 5 == 0:
            print('Buzz')
        else:
            print(i)
    ```

- - can you write a fizzbuzz in JavaScript?
  - |
    Here's FizzBuzz:

    ```
    for (let i = 1; i <= 100; i++) {
        if (i % 15 === 0) console.log('FizzBuzz');
        else if (i % 3 === 0) console.log('Fizz');
        else if (i % 5 === 0) console.log('Buzz');
        else console.log(i);
    }
    ```

- - can you write a prime number checker in Python?
  - |
    Here's a prime number checker:

    ```
    def is_prime(n):
        if n <= 1:
            return False
        for i in range(2, int(n**0.5) + 1):
            if n % i == 0:
                return False
        return True
    ```

- - can you write a prime number checker in JavaScript?
  - |
    Here's a prime number checker:

    ```
    function isPrime(n) {
        if (n <= 1) return false;
        for (let i = 2; i <= Math.sqrt(n); i++) {
            if (n % i === 0) return false;
        }
        return true;
    }
    ```

- - can you write a factorial in TypeScript?
  - |
    Here's a factorial in TypeScript:

    ```
    function factorial(n: number): number {
        if (n === 0) return 1;
        return n * factorial(n - 1);
    }
    ```

- - can you write a class in TypeScript?
  - |
    Here's a class in TypeScript:

    ```
    class Animal {
        name: string;
        constructor(name: string) {
            this.name = name;
        }
        speak(): string {
            return "Generic sound";
        }
    }
    ```

- - can you write an interface in TypeScript?
  - |
    Here's an interface in TypeScript:

    ```
    interface Animal {
        name: string;
        speak(): string;
    }
    ```

- - can you write a union type in TypeScript?
  - |
    Here's a union type:

    ```
    type Status = 'success' | 'error' | 'pending';
    ```

- - can you write a generic function in TypeScript?
  - |
    Here's a generic function:

    ```
    function identity<T>(arg: T): T {
        return arg;
    }
    ```

- - can you write a type alias in TypeScript?
  - |
    Here's a type alias:

    ```
    type Point = {
        x: number;
        y: number;
    };
    ```

- - can you write a tuple in TypeScript?
  - |
    Here's a tuple:

    ```
    let tuple: [string, number] = ['Alice', 30];
    ```

- - can you write an enum in TypeScript?
  - |
    Here's an enum:

    ```
    enum Color {
        Red,
        Green,
        Blue,
    }
    ```

- - can you write a decorator in TypeScript?
  - |
    Here's a decorator:

    ```
    function log(target: any, propertyKey: string, descriptor: PropertyDescriptor) {
        const original = descriptor.value;
        descriptor.value = function(...args: any[]) {
            console.log('Called:', propertyKey, args);
            return original.apply(this, args);
        };
    }

    class MyClass {
        @log
        myMethod() {}
    }
    ```

- - can you write a promise in JavaScript?
  - |
    Here's a promise:

    ```
    const myPromise = new Promise((resolve, reject) => {
        setTimeout(() => resolve('Success!'), 1000);
    });
    myPromise.then(console.log);
    ```

- - can you write a promise in Python?
  - |
    Here's a promise-like pattern using asyncio:

    ```
    import asyncio

    async def my_async_func():
        await asyncio.sleep(1)
        return 'Success!'

    asyncio.run(my_async_func()).then(print)
    ```
    (Note: Python uses `await` and coroutines, not promises, but the pattern is similar.)

- - can you write a callback in JavaScript?
  - |
    Here's a callback:

    ```
    function greet(name, callback) {
        callback(`Hello, ${name}!`);
    }

    greet('Alice', console.log);
    ```

- - can you write a callback in Python?
  - |
    Here's a callback:

    ```
    def greet(name, callback):
        callback(f'Hello, {name}!')

    greet('Alice', print)
    ```

- - can you write a higher-order function in JavaScript?
  - |
    Here's a higher-order function:

    ```
    function multiplyBy(factor) {
        return function(number) {
            return number * factor;
        };
    }
    const double = multiplyBy(2);
    console.log(double(5)); // 10
    ```

- - can you write a higher-order function in Python?
  - |
    Here's a higher-order function:

    ```
    def multiply_by(factor):
        def inner(number):
            return number * factor
        return inner

    double = multiply_by(2)
    print(double(5))  # 10
    ```

- - can you write a curried function in JavaScript?
  - |
    Here's a curried function:

    ```
    const add = a => b => a + b;
    console.log(add(2)(3)); // 5
    ```

- - can you write a curried function in Python?
  - |
    Here's a curried function:

    ```
    def add(a):
        def inner(b):
            return a + b
        return inner

    print(add(2)(3))  # 5
    ```

- - can you write a closure in JavaScript?
  - |
    Here's a closure:

    ```
    function outer() {
        let count = 0;
        return function() {
            count += 1;
            return count;
        };
    }
    const counter = outer();
    console.log(counter()); // 1
    console.log(counter()); // 2
    ```

- - can you write a closure in Python?
  - |
    Here's a closure:

    ```
    def outer():
        count = 0
        def inner():
            nonlocal count
            count += 1
            return count
        return inner

    counter = outer()
    print(counter())  # 1
    print(counter())  # 2
    ```

- - can you write a memoization function in Python?
  - |
    Here's a memoization function:

    ```
    def memoize(func):
        cache = {}
        def wrapper(*args):
            if args not in cache:
                cache[args] = func(*args)
            return cache[args]
        return wrapper

    @memoize
    def fib(n):
        if n <= 1:
            return n
        return fib(n-1) + fib(n-2)
    ```

- - can you write a memoization function in JavaScript?
  - |
    Here's a memoization function:

    ```
    function memoize(fn) {
        const cache = {};
        return function(...args) {
            const key = JSON.stringify(args);
            if (!cache[key]) {
                cache[key] = fn(...args);
            }
            return cache[key];
        };
    }

    const fib = memoize(function(n) {
        if (n <= 1) return n;
        return fib(n-1) + fib(n-2);
    });
    ```

- - can you write a linked list in Python?
  - |
    Here's a linked list:

    ```
    class Node:
        def __init__(self, data):
            self.data = data
            self.next = None

    class LinkedList:
        def __init__(self):
            self.head = None

        def append(self, data):
            new_node = Node(data)
            if not self.head:
                self.head = new_node
                return
            last = self.head
            while last.next:
                last = last.next
            last.next = new_node
    ```

- - can you write a stack in Python?
  - |
    Here's a stack:

    ```
    class Stack:
        def __init__(self):
            self.items = []

        def push(self, item):
            self.items.append(item)

        def pop(self):
            return self.items.pop()

        def peek(self):
            return self.items[-1] if self.items else None

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a queue in Python?
  - |
    Here's a queue:

    ```
    from collections import deque

    class Queue:
        def __init__(self):
            self.items = deque()

        def enqueue(self, item):
            self.items.append(item)

        def dequeue(self):
            return self.items.popleft()

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a hash table in Python?
  - |
    Here's a hash table:

    ```
    class HashTable:
        def __init__(self, size=10):
            self.size = size
            self.table = [[] for _ in range(size)]

        def hash(self, key):
            return hash(key) % self.size

        def set(self, key, value):
            h = self.hash(key)
            for i, (k, v) in enumerate(self.table[h]:
                if k == key:
                    self.table[h][i] = (key, value)
                    return
            self.table[h].append((key, value))

        def get(self, key):
            h = self.hash(key)
            for k, v in self.table[h]:
                if k == key:
                    return v
            return None
    ```

- - can you write a heap in Python?
  - |
    Here's a heap using heapq:

    ```
    import heapq

    h = []
    heapq.heappush(h, 5)
    heapq.heappush(h, 1)
    heapq.heappush(h, 3)
    print(heapq.heappop(h))  # 1
    ```

- - can you write a priority queue in Python?
  - |
    Here's a priority queue:

    ```
    import heapq

    class PriorityQueue:
        def __init__(self):
            self.heap = []

        def push(self, item, priority):
            heapq.heappush(self.heap, (priority, item))

        def pop(self):
            return heapq.heappop(self.heap)
    ```

- - can you write a trie in Python?
  - |
    Here's a trie:

    ```
    class TrieNode:
        def __init__(self):
            self.children = {}
            self.is_end = False

    class Trie:
        def __init__(self):
            self.root = TrieNode()

        def insert(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    node.children[char] = TrieNode()
                node = node.children[char]
            node.is_end = True

        def search(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    return False
                node = node.children[char]
            return node.is_end
    ```

- - can you write a breadth-first search in Python?
  - |
    Here's BFS for a graph:

    ```
    from collections import deque

    def bfs(graph, start):
        visited = set()
        queue = deque([start])
        while queue:
            node = queue.popleft()
            if node not in visited:
                print(node)
                visited.add(node)
                for neighbor in graph[node]:
                    queue.append(neighbor)
    ```

- - can you write a depth-first search in Python?
  - |
    Here's DFS for a graph:

    ```
    def dfs(graph, start, visited=None):
        if visited is None:
            visited = set()
        print(start)
        visited.add(start)
        for neighbor in graph[start]:
            if neighbor not in visited:
                dfs(graph, neighbor, visited)
    ```

- - can you write Dijkstra's algorithm in Python?
  - |
    Here's Dijkstra's algorithm:

    ```
    import heapq

    def diijkstra(graph, start):
        distances = {node: float('infinity') for node in graph}
        distances[start] = 0
        heap = [(0, start)]
        while heap:
            current_dist, current_node = heapq.heappop(heap)
            if current_dist > distances[current_node]:
                continue
            for neighbor, weight in graph[current_node].items():
                distance = current_dist + weight
                if distance < distances[neighbor]:
                    distances[neighbor] = distance
                    heapq.heappush(heap, (distance, neighbor))
        return distances
    ```

- - can you write a palindrome checker in Python?
  - |
    Here's a palindrome checker:

    ```
    def is_palindrome(s):
        return s == s[::-1]
    ```

- - can you write a palindrome checker in JavaScript?
  - |
    Here's a palindrome checker:

    ```
    function isPalindrome(s) {
        return s === s.split('').reverse().join('');
    }
    ```

- - can you write a fizzbuzz in Python?
  - |
    Here's FizzBuzz:

    ```
    for i in range(1, 101):
        if i % 15 == 0:
            print('FizzBuzz')
        elif i % 3 == 0:
            print('Fizz')
        elif i % 5 == 0:
            print('Buzz')
        else:
            print(i)
    ```

- - can you write a fizzbuzz in JavaScript?
  - |
    Here's FizzBuzz:

    ```
    for (let i = 1; i <= 100; i++) {
        if (i % 15 === 0) console.log('FizzBuzz');
        else if (i % 3 === 0) console.log('Fizz');
        else if (i % 5 === 0) console.log('Buzz');
        else console.log(i);
    }
    ```

- - can you write a prime number checker in Python?
  - |
    Here's a prime number checker:

    ```
    def is_prime(n):
        if n <= 1:
            return False
        for i in range(2, int(n**0.5) + 1):
            if n % i == 0:
                return False
        return True
    ```

- - can you write a prime number checker in JavaScript?
  - |
    Here's a prime number checker:

    ```
    function isPrime(n) {
        if (n <= 1) return false;
        for (let i = 2; i <= Math.sqrt(n); i++) {
            if (n % i === 0) return false;
        }
        return true;
    }
    ```

- - can you write a factorial in TypeScript?
  - |
    Here's a factorial in TypeScript:

    ```
    function factorial(n: number): number {
        if (n === 0) return 1;
        return n * factorial(n - 1);
    }
    ```

- - can you write a class in TypeScript?
  - |
    Here's a class in TypeScript:

    ```
    class Animal {
        name: string;
        constructor(name: string) {
            this.name = name;
        }
        speak(): string {
            return "Generic sound";
        }
    }
    ```

- - can you write an interface in TypeScript?
  - |
    Here's an interface in TypeScript:

    ```
    interface Animal {
        name: string;
        speak(): string;
    }
    ```

- - can you write a union type in TypeScript?
  - |
    Here's a union type:

    ```
    type Status = 'success' | 'error' | 'pending';
    ```

- - can you write a generic function in TypeScript?
  - |
    Here's a generic function:

    ```
    function identity<T>(arg: T): T {
        return arg;
    }
    ```

- - can you write a type alias in TypeScript?
  - |
    Here's a type alias:

    ```
    type Point = {
        x: number;
        y: number;
    };
    ```

- - can you write a tuple in TypeScript?
  - |
    Here's a tuple:

    ```
    let tuple: [string, number] = ['Alice', 30];
    ```

- - can you write an enum in TypeScript?
  - |
    Here's an enum:

    ```
    enum Color {
        Red,
        Green,
        Blue,
    }
    ```

- - can you write a decorator in TypeScript?
  - |
    Here's a decorator:

    ```
    function log(target: any, propertyKey: string, descriptor: PropertyDescriptor) {
        const original = descriptor.value;
        descriptor.value = function(...args: any[]) {
            console.log('Called:', propertyKey, args);
            return original.apply(this, args);
        };
    }

    class MyClass {
        @log
        myMethod() {}
    }
    ```

- - can you write a promise in JavaScript?
  - |
    Here's a promise:

    ```
    const myPromise = new Promise((resolve, reject) => {
        setTimeout(() => resolve('Success!'), 1000);
    });
    myPromise.then(console.log);
    ```

- - can you write a promise in Python?
  - |
    Here's a promise-like pattern using asyncio:

    ```
    import asyncio

    async def my_async_func():
        await asyncio.sleep(1)
        return 'Success!'

    asyncio.run(my_async_func()).then(print)
    ```
    (Note: Python uses `await` and coroutines, not promises, but the pattern is similar.)

- - can you write a callback in JavaScript?
  - |
    Here's a callback:

    ```
    function greet(name, callback) {
        callback(`Hello, ${name}!`);
    }

    greet('Alice', console.log);
    ```

- - can you write a callback in Python?
  - |
    Here's a callback:

    ```
    def greet(name, callback):
        callback(f'Hello, {name}!')

    greet('Alice', print)
    ```

- - can you write a higher-order function in JavaScript?
  - |
    Here's a higher-order function:

    ```
    function multiplyBy(factor) {
        return function(number) {
            return number * factor;
        };
    }
    const double = multiplyBy(2);
    console.log(double(5)); // 10
    ```

- - can you write a higher-order function in Python?
  - |
    Here's a higher-order function:

    ```
    def multiply_by(factor):
        def inner(number):
            return number * factor
        return inner

    double = multiply_by(2)
    print(double(5))  # 10
    ```

- - can you write a curried function in JavaScript?
  - |
    Here's a curried function:

    ```
    const add = a => b => a + b;
    console.log(add(2)(3)); // 5
    ```

- - can you write a curried function in Python?
  - |
    Here's a curried function:

    ```
    def add(a):
        def inner(b):
            return a + b
        return inner

    print(add(2)(3))  # 5
    ```

- - can you write a closure in JavaScript?
  - |
    Here's a closure:

    ```
    function outer() {
        let count = 0;
        return function() {
            count += 1;
            return count;
        };
    }
    const counter = outer();
    console.log(counter()); // 1
    console.log(counter()); // 2
    ```

- - can you write a closure in Python?
  - |
    Here's a closure:

    ```
    def outer():
        count = 0
        def inner():
            nonlocal count
            count += 1
            return count
        return inner

    counter = outer()
    print(counter())  # 1
    print(counter())  # 2
    ```

- - can you write a memoization function in Python?
  - |
    Here's a memoization function:

    ```
    def memoize(func):
        cache = {}
        def wrapper(*args):
            if args not in cache:
                cache[args] = func(*args)
            return cache[args]
        return wrapper

    @memoize
    def fib(n):
        if n <= 1:
            return n
        return fib(n-1) + fib(n-2)
    ```

- - can you write a memoization function in JavaScript?
  - |
    Here's a memoization function:

    ```
    function memoize(fn) {
        const cache = {};
        return function(...args) {
            const key = JSON.stringify(args);
            if (!cache[key]) {
                cache[key] = fn(...args);
            }
            return cache[key];
        };
    }

    const fib = memoize(function(n) {
        if (n <= 1) return n;
        return fib(n-1) + fib(n-2);
    });
    ```

- - can you write a linked list in Python?
  - |
    Here's a linked list:

    ```
    class Node:
        def __init__(self, data):
            self.data = data
            self.next = None

    class LinkedList:
        def __init__(self):
            self.head = None

        def append(self, data):
            new_node = Node(data)
            if not self.head:
                self.head = new_node
                return
            last = self.head
            while last.next:
                last = last.next
            last.next = new_node
    ```

- - can you write a stack in Python?
  - |
    Here's a stack:

    ```
    class Stack:
        def __init__(self):
            self.items = []

        def push(self, item):
            self.items.append(item)

        def pop(self):
            return self.items.pop()

        def peek(self):
            return self.items[-1] if self.items else None

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a queue in Python?
  - |
    Here's a queue:

    ```
    from collections import deque

    class Queue:
        def __init__(self):
            self.items = deque()

        def enqueue(self, item):
            self.items.append(item)

        def dequeue(self):
            return self.items.popleft()

        def is_empty(self):
            return len(self.items) == 0
    ```

- - can you write a hash table in Python?
  - |
    Here's a hash table:

    ```
    class HashTable:
        def __init__(self, size=10):
            self.size = size
            self.table = [[] for _ in range(size)]

        def hash(self, key):
            return hash(key) % self.size

        def set(self, key, value):
            h = self.hash(key)
            for i, (k, v) in enumerate(self.table[h]):
                if k == key:
                    self.table[h][i] = (key, value)
                    return
            self.table[h].append((key, value))

        def get(self, key):
            h = self.hash(key)
            for k, v in self.table[h]:
                if k == key:
                    return v
            return None
    ```

- - can you write a heap in Python?
  - |
    Here's a heap using heapq:

    ```
    import heapq

    h = []
    heapq.heappush(h, 5)
    heapq.heappush(h, 1)
    heapq.heappush(h, 3)
    print(heapq.heappop(h))  # 1
    ```

- - can you write a priority queue in Python?
  - |
    Here's a priority queue:

    ```
    import heapq

    class PriorityQueue:
        def __init__(self):
            self.heap = []

        def push(self, item, priority):
            heapq.heappush(self.heap, (priority, item))

        def pop(self):
            return heapq.heappop(self.heap)
    ```

- - can you write a trie in Python?
  - |
    Here's a trie:

    ```
    class TrieNode:
        def __init__(self):
            self.children = {}
            self.is_end = False

    class Trie:
        def __init__(self):
            self.root = TrieNode()

        def insert(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    node.children[char] = TrieNode()
                node = node.children[char]
            node.is_end = True

        def search(self, word):
            node = self.root
            for char in word:
                if char not in node.children:
                    return False
                node = node.children[char]
            return node.is_end
    ```

- - can you write a breadth-first search in Python?
  - |
    Here's BFS for a graph:

    ```
    from collections import deque

    def bfs(graph, start):
        visited = set()
        queue = deque([start])
        while queue:
            node = queue.popleft()
            if node not in visited:
                print(node)
                visited.add(node)
                for neighbor in graph[node]:
                    queue.append(neighbor)
    ```

- - can you write a depth-first search in Python?
  - |
    Here's DFS for a graph:

    ```
    def dfs(graph, start, visited=None):
        if visited is None:
            visited = set()
        print(start)
        visited.add(start)
        for neighbor in graph[start]:
            if neighbor not in visited:
                dfs(graph, neighbor, visited)
    ```

- - can you write Dijkstra's algorithm in Python?
  - |
    Here's Dijkstra's algorithm:

    ```
    import heapq

    def diijkstra(graph, start):
        distances = {node: float('infinity') for node in graph}
        distances[start] = 0
        heap = [(0, start)]
        while heap:
            current_dist, current_node = heapq.heappop(heap)
            if current_dist > distances[current_node]:
                continue
            for neighbor, weight in graph[current_node].items():
                distance = current_dist + weight
                if distance < distances[neighbor]:
                    distances[neighbor] = distance
                    heapq.heappush(heap, (distance, neighbor))
        return distances
    ```

- - can you write a palindrome checker in Python?
  - |
    Here's a palindrome checker:

    ```
    def is_palindrome(s):
        return s == s[::-1]
    ```

- - can you write a palindrome checker in JavaScript?
  - |
    Here's a palindrome checker:

    ```
    function isPalindrome(s) {
        return s === s.split('').reverse().join('');
    }
    ```
